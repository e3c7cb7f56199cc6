"""The figures of docs/air.md: a Dryden PSD against MIL-F-8785C, the ground-effect curve,
Johnson's vortex-ring inflow and (through ``heli envelope``) the trim envelope."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.signal import welch

from heli_dynamics.params import load_params
from heli_dynamics.physics import vortex_ring as vr
from heli_dynamics.physics.ground_effect import ground_coefficient
from heli_dynamics.turbulence import Dryden, dryden_psd, intensity

from ..plots import _save, plt


def turbulence_psd(path, airspeed: float = 10.0, height: float = 30.0, seconds: float = 4000.0):
    """Welch PSD of generated u, v, w against the analytic spectra (moderate level)."""
    dt, sigma = 0.01, intensity('moderate')
    gen = Dryden(sigma, 1.55, seed=7)
    series = np.array([gen.step(dt, airspeed, height) for _ in range(int(seconds / dt))])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for index, name in enumerate('uvw'):
        f, pxx = welch(series[:, index], fs=1 / dt, nperseg=8192)
        ax.loglog(f[1:], pxx[1:], alpha=0.6, label=f'{name}_g generated (Welch)')
        ax.loglog(f[1:], 2 * math.pi * dryden_psd(name, 2 * math.pi * f[1:], airspeed, height,
                                                  sigma), 'k--', lw=0.8)
    ax.set_xlabel('frequency [Hz]')
    ax.set_ylabel('PSD [(m/s)^2/Hz]')
    ax.set_title(f'Dryden, moderate (sigma_w {sigma:.2f} m/s), V {airspeed:g} m/s, h {height:g} m;'
                 ' dashed: MIL-F-8785C')
    ax.legend(fontsize=8)
    ax.grid(True, which='both', alpha=0.3)
    return _save(fig, path)


def ground_effect_curve(path):
    """Cheeseman-Bennett inflow and thrust ratios of the X-Cell's rotor against height."""
    radius = load_params('gavrilets').R_mr
    z = np.linspace(0.25, 3.0, 200) * radius
    c = np.array([ground_coefficient(radius, h) for h in z])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(z / radius, 1 - c, label='v_IGE / v_OGE at constant thrust')
    ax.plot(z / radius, 1 / (1 - c), label='T_IGE / T_OGE at constant power (hover)')
    ax.axvline(0.5, color='grey', ls=':', label='z = R/2: held below')
    ax.set_xlabel('rotor height over radius z/R')
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title('Ground effect (Cheeseman and Bennett 1955)')
    return _save(fig, path)


def vortex_ring_curve(path):
    """Johnson's induced velocity against momentum theory in descent, several edgewise speeds."""
    vz = np.linspace(-3.0, 1.0, 400)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(vz, [vr.momentum_climb(0.0, z)[0] for z in vz], 'k:', label='momentum, climb branch')
    for vx in (0.0, 0.4, 0.8, 1.0):
        ax.plot(vz, [vr.johnson_inflow(vx, z)[0] for z in vz], label=f'Johnson, V_x = {vx:g} v_h')
    ax.set_xlabel('axial speed V_z / v_h (> 0 climb)')
    ax.set_ylabel('induced velocity v / v_h')
    ax.set_ylim(0, 3.5)
    ax.axvspan(vr.VZ_E, vr.VZ_D, color='red', alpha=0.08, label='vortex ring state (V_x = 0)')
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title('Vortex ring state inflow (Johnson, NASA/TP-2005-213477)')
    return _save(fig, path)


def write_all(folder) -> list:
    """All three figures into ``folder`` (the envelope map comes from heli envelope)."""
    folder = Path(folder)
    return [turbulence_psd(folder / 'air-turbulence-psd.png'),
            ground_effect_curve(folder / 'air-ground-effect.png'),
            vortex_ring_curve(folder / 'air-vortex-ring.png')]
