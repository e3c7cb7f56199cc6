"""Magnetometer: the Earth's main field at the origin from IGRF-14 (through ppigrf),
rotated into the body, plus a hard-iron offset, a slow bias and white noise [T].

The field is evaluated once at the origin and date: over a flight of a few kilometres
it changes by a few nT per km, far below the sensor's noise.
"""
from __future__ import annotations

import datetime
import math
from dataclasses import dataclass

import numpy as np

from .noise import Bias, NormalStream, white_sigma

NANOTESLA = 1e-9


@dataclass(frozen=True)
class MagSpec:
    """Magnetometer error parameters (tesla)."""

    noise_density: float = 0.4e-3 * 1e-4    # T/sqrt(Hz): PX4 magnetometer plugin 0.4e-3 G
    bias_walk: float = 6.4e-6 * 1e-4        # T/s/sqrt(Hz): PX4 random walk 6.4e-6 G
    bias_tau: float = 600.0                 # s, PX4
    hard_iron: tuple = (0.0, 0.0, 0.0)      # T, FRD: a fixed offset (ArduPilot MAG1_OFS 0)

    def variance(self, period: float) -> float:
        """Per-axis variance of the error at a sample ``period`` [s] [T^2] (the hard-iron
        offset is a known calibration term, not counted)."""
        return float(white_sigma(self.noise_density, period) ** 2
                     + Bias.sigma(0.0, self.bias_walk, self.bias_tau) ** 2)


def earth_field(latitude: float, longitude: float, height: float,
                date: datetime.date) -> np.ndarray:
    """IGRF-14 main field, north, east, down [T], at a geodetic latitude, longitude [rad]
    and height [m] on ``date`` (ppigrf takes degrees and km, returns east, north, up nT)."""
    import ppigrf  # imports pandas: only when a magnetometer is made
    east, north, up = ppigrf.igrf(math.degrees(longitude), math.degrees(latitude),
                                  height / 1000.0, datetime.datetime(date.year, date.month, date.day))
    return np.array([float(np.ravel(north)[0]), float(np.ravel(east)[0]),
                     -float(np.ravel(up)[0])]) * NANOTESLA


class Magnetometer:
    """One magnetometer sampled every ``period`` [s] in the field ``field_ned`` [T]."""

    def __init__(self, spec: MagSpec, field_ned, period: float, rng: np.random.Generator,
                 noisy: bool):
        self.spec, self.noisy = spec, noisy
        self.field_ned = np.asarray(field_ned, dtype=float)
        self._normals = NormalStream(rng, 6)
        self._bias = Bias.settled(Bias.sigma(0.0, spec.bias_walk, spec.bias_tau), spec.bias_tau,
                                  period, rng.standard_normal(3))
        self._white = white_sigma(spec.noise_density, period)
        self._hard_iron = np.asarray(spec.hard_iron, dtype=float)

    def measure(self, body_to_ned) -> np.ndarray:
        """The field in body FRD axes [T] at attitude ``body_to_ned`` (3x3 rotation)."""
        field = np.asarray(body_to_ned).T @ self.field_ned
        if not self.noisy:
            return field
        n = self._normals.next()
        return field + self._hard_iron + self._bias.advance(n[0:3]) + self._white * n[3:6]
