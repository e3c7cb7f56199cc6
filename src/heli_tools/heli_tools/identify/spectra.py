"""Frequency responses from flight records: composite windows, conditioned multi-input.

For each window length the records' auto and cross spectra of every input and output are
Welch averages (Hann windows, 80 % overlap, scipy.signal.csd), summed over the records
with the number of windows each gave (records that are pieces of one flight test). The
responses are conditioned on all excited inputs, ``H = S_yu S_uu^-1`` at each frequency,
so that a stick the pilot or a controller moved while another was swept does not bias
the swept one's response; each pair's partial coherence (the coherence of that input with
that output once the other inputs are removed) comes from the inverse of the spectral
matrix of the inputs and that output. The window lengths are then combined into one
composite response, as CIFER does: at each frequency the estimates of the windows long
enough to hold two of its periods are averaged with the weights of their random errors,
``1 / eps^2 = 2 n_d gamma^2 / (1 - gamma^2)`` (Bendat and Piersol), so the long windows
give the low frequencies and the many short windows the low-noise high ones.

Frequencies in Hz, records in SI units and rad.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

#: Overlap of consecutive windows (CIFER's default).
OVERLAP = 0.8
#: A window resolves frequencies from this many periods per window up.
PERIODS_PER_WINDOW = 2.0
#: Coherence above which a window's estimate counts with the weight of 0.99 (caps 1/eps^2).
MAX_COHERENCE = 0.99
#: Inputs whose variance is below this fraction of the most-excited input's are not excited.
EXCITED_FRACTION = 1e-6
#: An input excites the frequencies where its power per log frequency (f times the
#: autospectrum, flat over an exponential sweep's band) is at least this fraction of its
#: peak (-10 dB): elsewhere a stabilizing loop's feedback, not the sweep, moves the stick,
#: and the estimate tends to the inverse of the controller.
EXCITED_BAND = 0.1


@dataclass(frozen=True)
class Responses:
    """Composite frequency responses ``h[f, output, input]`` with their partial coherence
    ``coherence[f, output, input]`` on ``freq_hz``; NaN where no window resolves a frequency
    or an input was not excited."""

    freq_hz: np.ndarray
    h: np.ndarray
    coherence: np.ndarray
    input_power: np.ndarray       # [f, input]: autospectrum of each input, composite [rad^2/Hz]
    input_names: tuple
    output_names: tuple
    windows_s: tuple

    def pair(self, input_name: str, output_name: str) -> tuple:
        """(h, coherence) of one input-output pair over ``freq_hz``, the coherence NaN
        outside the band the input excites (:data:`EXCITED_BAND`)."""
        i, j = self.output_names.index(output_name), self.input_names.index(input_name)
        power = self.freq_hz * self.input_power[:, j]
        excited = power >= EXCITED_BAND * np.nanmax(power) if np.any(power > 0) else power > 0
        return self.h[:, i, j], np.where(excited, self.coherence[:, i, j], np.nan)


def spectral_matrix(records, fs: float, nperseg: int) -> tuple:
    """(frequencies, S[f, a, b] = E[conj(Z_a) Z_b], windows averaged) of the columns of the
    records (each an (N, n) array of deviations), summed over those at least one window
    long; (None, None, 0) when none is."""
    total, count, freq = None, 0, None
    step = max(1, int(round(nperseg * (1.0 - OVERLAP))))
    for z in records:
        if len(z) < nperseg:
            continue
        windows = 1 + (len(z) - nperseg) // step
        freq, s = scipy.signal.csd(z.T[:, None, :], z.T[None, :, :], fs=fs, window='hann',
                                   nperseg=nperseg, noverlap=nperseg - step, detrend='linear',
                                   axis=-1)
        s = np.moveaxis(s, -1, 0)
        total = s * windows if total is None else total + s * windows
        count += windows
    if total is None:
        return None, None, 0
    return freq, total / count, count


def conditioned(s, n_inputs: int, excited) -> tuple:
    """(H[f, output, input], partial coherence[f, output, input]) from the spectral matrix
    ``s`` whose first ``n_inputs`` variables are the inputs; only the ``excited`` inputs
    (a boolean mask) take part, the others are NaN."""
    n_f, n = s.shape[0], s.shape[1]
    n_out = n - n_inputs
    h = np.full((n_f, n_out, n_inputs), np.nan, dtype=complex)
    gamma = np.full((n_f, n_out, n_inputs), np.nan)
    used = np.flatnonzero(excited)
    if not len(used):
        return h, gamma
    s_uu = s[:, used[:, None], used[None, :]]
    for k in range(n_out):
        s_uy = s[:, used, n_inputs + k]
        h_k = np.linalg.solve(s_uu, s_uy[..., None])[..., 0]
        h[:, k, used] = h_k
        block = np.concatenate([used, [n_inputs + k]])
        inverse = np.linalg.inv(s[:, block[:, None], block[None, :]])
        diagonal = np.real(np.diagonal(inverse, axis1=1, axis2=2))
        top = np.abs(inverse[:, :-1, -1]) ** 2
        gamma[:, k, used] = np.clip(top / (diagonal[:, :-1] * diagonal[:, -1:]), 0.0, 1.0)
    return h, gamma


def composite(records, fs: float, input_names, output_names, windows_s, freq_hz) -> Responses:
    """The composite responses of the records (each an (N, inputs + outputs) array of
    deviations sampled at ``fs`` [Hz]) over the window lengths ``windows_s`` [s], on the
    grid ``freq_hz``."""
    n_in = len(input_names)
    variance = np.array([sum(float(np.var(z[:, j])) * len(z) for z in records)
                         for j in range(n_in)])
    excited = variance > EXCITED_FRACTION * max(variance.max(), 1e-300)
    shape = (len(freq_hz), len(output_names), n_in)
    weight_sum = np.zeros(shape)
    h_sum = np.zeros(shape, dtype=complex)
    gamma_sum = np.zeros(shape)
    power_sum, power_weight = np.zeros((len(freq_hz), n_in)), np.zeros((len(freq_hz), n_in))
    for window in windows_s:
        nperseg = int(round(window * fs))
        freq, s, count = spectral_matrix(records, fs, nperseg)
        if s is None:
            continue
        h, gamma = conditioned(s, n_in, excited)
        resolved = (freq_hz >= PERIODS_PER_WINDOW / window) & (freq_hz <= freq[-1])
        on_grid_h = _interpolate(freq, h, freq_hz)
        on_grid_g = np.clip(_interpolate(freq, gamma, freq_hz).real, 0.0, 1.0)
        capped = np.minimum(on_grid_g, MAX_COHERENCE)
        weight = 2.0 * count * capped / (1.0 - capped)
        weight = np.where(resolved[:, None, None] & np.isfinite(weight), weight, 0.0)
        h_sum += weight * np.nan_to_num(on_grid_h)
        gamma_sum += weight * np.nan_to_num(on_grid_g)
        weight_sum += weight
        power = _interpolate(freq, np.real(np.diagonal(s, axis1=1, axis2=2))[:, :n_in], freq_hz)
        power_sum += count * resolved[:, None] * power
        power_weight += count * resolved[:, None]
    with np.errstate(invalid='ignore', divide='ignore'):
        h = np.where(weight_sum > 0, h_sum / weight_sum, np.nan)
        gamma = np.where(weight_sum > 0, gamma_sum / weight_sum, np.nan)
        power = np.where(power_weight > 0, power_sum / power_weight, np.nan)
    return Responses(np.asarray(freq_hz, float), h, gamma, power, tuple(input_names),
                     tuple(output_names), tuple(windows_s))


def _interpolate(freq, values, at) -> np.ndarray:
    """``values[f, ...]`` interpolated linearly in f at ``at`` (real and imaginary parts)."""
    flat = values.reshape(len(freq), -1)
    out = np.empty((len(at), flat.shape[1]), dtype=values.dtype)
    for k in range(flat.shape[1]):
        column = flat[:, k]
        if np.iscomplexobj(column):
            out[:, k] = (np.interp(at, freq, column.real) + 1j * np.interp(at, freq, column.imag))
        else:
            out[:, k] = np.interp(at, freq, column)
    return out.reshape((len(at),) + values.shape[1:])
