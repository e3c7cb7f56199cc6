"""PNG figures: mode-shape bar plots (as the paper's Figures 12-22), root locus, overlays,
and the campaign figures (metric distributions, the eigenvalue cloud, influence scatter).

matplotlib with the Agg backend, so no display is needed.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use('Agg')
import matplotlib.pyplot as plt


def mode_shapes(modes, path, title: str) -> Path:
    """One bar chart per mode: |normalized shape| per state (eqs. 64-65), phase as text."""
    cols = min(3, len(modes))
    rows = math.ceil(len(modes) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax, mode in zip(axes.flat, modes):
        mag = mode.shape_magnitude
        ax.bar(range(len(mag)), mag, color='tab:blue')
        ax.set_xticks(range(len(mag)), mode.state_names, rotation=45, fontsize=8)
        ax.set_ylim(0, 1.1)
        lam = mode.eigenvalue
        imag = f' ± {lam.imag:.3g}i' if lam.imag else ''
        ax.set_title(f'{mode.name}\n{lam.real:.3g}{imag} 1/s', fontsize=9)
    for ax in list(axes.flat)[len(modes):]:
        ax.axis('off')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def root_locus(rows, path, title: str) -> Path:
    """Eigenvalues against the speed of each sweep point (colour = speed [m/s])."""
    fig, (ax_all, ax_slow) = plt.subplots(1, 2, figsize=(11, 4.5))
    speeds = [row['speed'] for row in rows]
    norm = matplotlib.colors.Normalize(min(speeds), max(speeds) or 1.0)
    for ax in (ax_all, ax_slow):
        for row in rows:
            for mode in row['modes']:
                re, im = mode['eigenvalue']
                ax.scatter([re, re], [im, -im], c=[row['speed']] * 2, cmap='viridis', norm=norm, s=9)
        ax.axvline(0.0, color='grey', lw=0.8)
        ax.axhline(0.0, color='grey', lw=0.8)
        ax.set_xlabel('real [1/s]')
        ax.set_ylabel('imaginary [rad/s]')
    ax_all.set_title('all modes')
    ax_slow.set_xlim(-2.5, 0.5)
    ax_slow.set_ylim(-8, 8)
    ax_slow.set_title('slow modes')
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap='viridis'), ax=ax_slow,
                 label='speed [m/s]')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def overlays(responses, path, title: str, states) -> Path:
    """Linear (dashed) against nonlinear (solid) responses divided by the doublet amplitude,
    one column per amplitude, one row per state."""
    fig, axes = plt.subplots(len(states), len(responses), figsize=(3.2 * len(responses),
                                                                   1.9 * len(states)),
                             squeeze=False, sharex=True)
    for col, resp in enumerate(responses):
        for row, name in enumerate(states):
            j = resp.state_names.index(name)
            ax = axes[row, col]
            ax.plot(resp.time, resp.nonlinear[:, j] / resp.amplitude, 'k-', lw=1.2,
                    label='nonlinear')
            ax.plot(resp.time, resp.linear[:, j] / resp.amplitude, 'r--', lw=1.0, label='linear')
            if col == 0:
                ax.set_ylabel(f'{name} / A', fontsize=8)
            if row == 0:
                ax.set_title(f'A = {resp.fraction:.3g} x limit', fontsize=9)
        axes[-1, col].set_xlabel('t [s]')
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def distributions(columns: dict, path, title: str) -> Path:
    """Per metric (``columns``: label -> finite values), its histogram (bars, left axis) and
    its empirical CDF (line, right axis)."""
    cols = min(3, len(columns))
    rows = math.ceil(len(columns) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax, (label, values) in zip(axes.flat, columns.items()):
        values = np.sort(np.asarray(values, dtype=float))
        ax.set_xlabel(label, fontsize=8)
        if not len(values):
            ax.text(0.5, 0.5, 'no finite values', ha='center', transform=ax.transAxes)
            continue
        ax.hist(values, bins=min(40, max(5, len(values) // 10)), color='tab:blue', alpha=0.6)
        ax.set_ylabel('runs', fontsize=8)
        cdf = ax.twinx()
        cdf.plot(values, np.arange(1, len(values) + 1) / len(values), 'k-', lw=1.2)
        cdf.set_ylim(0, 1.02)
        cdf.set_ylabel('CDF', fontsize=8)
    for ax in list(axes.flat)[len(columns):]:
        ax.axis('off')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def eigenvalue_cloud(real, imag, nominal, path, title: str) -> Path:
    """Every run's eigenvalues on the complex plane (dots), the nominal's (crosses): all of
    them, and the slow ones."""
    fig, (ax_all, ax_slow) = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax in (ax_all, ax_slow):
        ax.scatter(real, imag, s=3, alpha=0.25, color='tab:blue', label='runs')
        ax.scatter(np.real(nominal), np.imag(nominal), marker='x', s=40, color='tab:red',
                   label='nominal')
        ax.axvline(0.0, color='grey', lw=0.8)
        ax.axhline(0.0, color='grey', lw=0.8)
        ax.set_xlabel('real [1/s]')
        ax.set_ylabel('imaginary [rad/s]')
    ax_all.set_title('all modes')
    ax_all.legend(fontsize=8)
    ax_slow.set_xlim(-1.5, 0.5)
    ax_slow.set_ylim(-1.0, 1.0)
    ax_slow.set_title('slow modes')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def influence(x_columns: dict, y, y_label: str, passed, path, title: str) -> Path:
    """``y`` against each parameter of ``x_columns`` (label -> values), runs that meet the
    requirements in blue, the others in red."""
    fig, axes = plt.subplots(1, len(x_columns), figsize=(4.2 * len(x_columns), 3.4),
                             squeeze=False)
    passed = np.asarray(passed, dtype=bool)
    y = np.asarray(y, dtype=float)
    for ax, (label, x) in zip(axes.flat, x_columns.items()):
        x = np.asarray(x, dtype=float)
        ax.scatter(x[passed], y[passed], s=5, color='tab:blue', alpha=0.5, label='meets')
        ax.scatter(x[~passed], y[~passed], s=7, color='tab:red', alpha=0.7, label='fails')
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel(y_label, fontsize=8)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def relative_to(path, base) -> Path:
    """``path`` relative to ``base`` when it lies inside it (for links in reports)."""
    path, base = Path(path), Path(base)
    return path.relative_to(base) if path.is_relative_to(base) else path



def flight_overlay(validation, path, title: str) -> Path:
    """Recorded (solid) against linear-model (dashed) state deviations, under the input."""
    names = list(validation.metrics)
    fig, axes = plt.subplots(5, 2, figsize=(10, 10), sharex=True)
    t = validation.time
    axes[0, 0].plot(t, validation.inputs, 'b-', lw=1.0)
    axes[0, 0].set_ylabel(f'{validation.input_name} [rad]', fontsize=8)
    for k, (ax, name) in enumerate(zip(list(axes.flat)[1:], names)):
        ax.plot(t, validation.recorded[:, k], 'k-', lw=1.2, label='recorded')
        ax.plot(t, validation.linear[:, k], 'r--', lw=1.0, label='linear model')
        mark = ' (primary)' if name in validation.primary else ''
        ax.set_ylabel(f'd{name}{mark}', fontsize=8)
    axes[0, 1].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel('sim time [s]')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def bode(frequency, path, title: str) -> Path:
    """Estimated frequency response (dots) against the linear model's (line)."""
    omega = 2 * math.pi * frequency['freq_hz']
    fig, (ax_mag, ax_phase) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for values, style, label in ((frequency['estimate'], 'ko', 'from the flight (H1)'),
                                 (frequency['model'], 'r-', 'linear model')):
        ax_mag.semilogx(omega, 20 * np.log10(np.abs(values)), style, ms=3, label=label)
        ax_phase.semilogx(omega, np.degrees(np.unwrap(np.angle(values))), style, ms=3)
    ax_mag.set_ylabel('magnitude [dB]')
    ax_phase.set_ylabel('phase [deg]')
    ax_phase.set_xlabel('frequency [rad/s]')
    ax_mag.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def plot_envelope(result: dict, path) -> Path:
    """The trim envelope of :func:`heli_tools.envelope.envelope_map`: speed x climb and
    speed x sideslip, one marker colour per reason."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    reasons = sorted({p['reason'] for key in ('speed_climb', 'speed_sideslip')
                      for p in result[key]})
    colours = {reason: plt.get_cmap('tab10')(i % 10) for i, reason in enumerate(reasons)}
    for ax, key, angle, label in ((axes[0], 'speed_climb', 'climb', 'flight-path angle [deg]'),
                                  (axes[1], 'speed_sideslip', 'sideslip',
                                   'sideslip [deg] (90 right, 180 rearward)')):
        for reason in reasons:
            points = [p for p in result[key] if p['reason'] == reason]
            if points:
                ax.scatter([p['speed'] for p in points], [p[angle] for p in points],
                           color=colours[reason], marker='o' if reason == 'trimmed' else 's',
                           s=28, label=reason)
        ax.set_xlabel('airspeed [m/s]')
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    handles, labels = axes[1].get_legend_handles_labels()
    more = [(h, t) for h, t in zip(*axes[0].get_legend_handles_labels()) if t not in labels]
    fig.legend(handles + [h for h, _ in more], labels + [t for _, t in more],
               loc='lower center', ncol=4, fontsize=8)
    fig.subplots_adjust(bottom=0.24)
    fig.suptitle(f'Trim envelope ({result.get("params", "")}, altitude '
                 f'{result["altitude"]:g} m, wind {np.linalg.norm(result["wind"]):g} m/s)')
    return _save(fig, path)
