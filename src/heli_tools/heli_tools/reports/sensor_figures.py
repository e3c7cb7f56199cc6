"""The figures of docs/sensors.md: Allan deviations of the default IMU against its
parameters, and the servos' Bode plot against [G15]'s transfer functions."""
from __future__ import annotations

import math
from pathlib import Path

import allantools
import numpy as np

from heli_dynamics import labels
from heli_dynamics.actuators import ServoSpec, channel_model
from heli_dynamics.sensors.imu import Imu, ImuSpec

from ..plots import _save, plt

#: IMU rate [Hz] and length [s] of the generated series.
RATE, SECONDS = 100.0, 4000.0


def allan_deviation(path, seed: int = 1):
    """Overlapping Allan deviation of the default IMU's gyro and accelerometer x axes (at
    rest), with the white-noise line N / sqrt(tau) and the random-walk line of the bias's
    driving density K sqrt(tau / 3) (the Gauss-Markov bias follows it for tau << its
    correlation time, then flattens)."""
    spec = ImuSpec()
    imu = Imu(spec, 1.0 / RATE, np.random.default_rng(seed), noisy=True)
    zero, level = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
    readings = [imu.measure(zero, zero, level) for _ in range(int(SECONDS * RATE))]
    taus = np.logspace(-2, math.log10(SECONDS / 10), 40)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, k, name, unit, density, walk, tau_c in (
            (axes[0], 0, 'gyro', 'rad/s', spec.gyro_noise_density, spec.gyro_bias_walk,
             spec.gyro_bias_tau),
            (axes[1], 1, 'accelerometer', 'm/s^2', spec.accel_noise_density, spec.accel_bias_walk,
             spec.accel_bias_tau)):
        series = np.array([r[k][0] for r in readings])
        tau, adev, _, _ = allantools.oadev(series, rate=RATE, data_type='freq', taus=taus)
        ax.loglog(tau, adev, 'b.-', label='generated (allantools oadev)')
        ax.loglog(tau, density / np.sqrt(tau), 'k--', lw=0.8, label=f'N / sqrt(tau), N = {density:.3g}')
        ax.loglog(tau, walk * np.sqrt(tau / 3.0), 'r--', lw=0.8,
                  label=f'K sqrt(tau/3), K = {walk:.3g} (tau_c {tau_c:g} s)')
        ax.set_xlabel('averaging time tau [s]')
        ax.set_ylabel(f'Allan deviation [{unit}]')
        ax.set_ylim(adev.min() / 3, adev.max() * 3)
        ax.set_title(f'{name} (default IMU, {SECONDS:g} s at {RATE:g} Hz)')
        ax.legend(fontsize=7)
        ax.grid(True, which='both', alpha=0.3)
    return _save(fig, path)


def _transfer(channel: int, s: np.ndarray) -> np.ndarray:
    """[G15] section 15.5 servo transfer functions written out, at the points ``s``."""
    if channel == labels.PED:
        wn, zeta = 2 * math.pi * 7.0, 0.6
        return wn * wn / (s * s + 2 * zeta * wn * s + wn * wn)
    return (s / 104 + 1) / (s / 33 + 1) * 36 ** 2 / (s * s + 36 * s + 36 ** 2)


def servo_bode(path):
    """Magnitude and phase of the swashplate and tail servos: [G15]'s formulas (lines) and
    the realization the sim integrates (points), with the 20 ms delay's extra phase."""
    spec = ServoSpec()
    f = np.logspace(-1, 2, 200)
    s = 2j * math.pi * f
    fig, (mag, phase) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    def degrees(response):
        return np.degrees(np.unwrap(np.angle(response)))

    for channel, name, color in ((labels.COLL, 'swashplate (coll, lat, long)', 'C0'),
                                 (labels.PED, 'tail', 'C1')):
        h = _transfer(channel, s)
        mag.semilogx(f, 20 * np.log10(np.abs(h)), color=color, label=f'{name}, [G15]')
        phase.semilogx(f, degrees(h), color=color, label=f'{name}, [G15]')
        phase.semilogx(f, degrees(h * np.exp(-s * spec.delay)), '--', color=color, lw=0.8,
                       label=f'{name}, with the {1e3 * spec.delay:g} ms delay')
        a, b = channel_model(spec, channel)
        realized = np.array([np.linalg.solve(sk * np.eye(len(b)) - a, b)[0] for sk in s])
        mag.semilogx(f[::20], 20 * np.log10(np.abs(realized[::20])), 'k.')
        phase.semilogx(f[::20], degrees(realized)[::20], 'k.')
    mag.set_ylabel('magnitude [dB]')
    phase.set_ylabel('phase [deg]')
    phase.set_xlabel('frequency [Hz]')
    mag.set_title('Servo dynamics (points: the state-space realization the sim integrates)')
    for ax in (mag, phase):
        ax.grid(True, which='both', alpha=0.3)
        ax.legend(fontsize=7)
    return _save(fig, path)


def write_all(folder) -> list:
    """Both figures into ``folder``."""
    folder = Path(folder)
    return [allan_deviation(folder / 'sensors-allan.png'),
            servo_bode(folder / 'sensors-servo-bode.png')]
