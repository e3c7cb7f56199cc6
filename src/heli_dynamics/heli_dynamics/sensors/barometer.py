"""Barometer: the static pressure of the ISA atmosphere at the vehicle's altitude, with
white noise and a slow drift (a Gauss-Markov bias: temperature and ageing).

The downwash's pressure error near the ground is not modelled (docs/sensors.md).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics.atmosphere import isa
from .noise import Bias, NormalStream


@dataclass(frozen=True)
class BaroSpec:
    """Barometer error parameters [Pa, 1 sigma]."""

    white: float = 1.0      # Pa, PX4 gazebo_barometer_plugin.cpp (1 Pa RMS, about 0.08 m)
    drift: float = 12.0     # Pa (about 1 m), Gauss-Markov settled deviation: a choice
    drift_tau: float = 300.0  # s, choice

    def variance(self) -> float:
        """Variance of the pressure error [Pa^2]: white noise plus the settled drift."""
        return self.white ** 2 + self.drift ** 2


class Barometer:
    """One barometer sampled every ``period`` [s]; with ``noisy`` False it reads the truth."""

    def __init__(self, spec: BaroSpec, field_elevation: float, temperature_offset: float,
                 period: float, rng: np.random.Generator, noisy: bool):
        self.spec, self.noisy = spec, noisy
        self.field_elevation, self.temperature_offset = field_elevation, temperature_offset
        self._normals = NormalStream(rng, 2)
        self._drift = Bias.settled(spec.drift, spec.drift_tau, period, rng.standard_normal(1))

    def true_pressure(self, height: float) -> float:
        """Static pressure [Pa] at ``height`` [m] above the field."""
        return isa(self.field_elevation + height, self.temperature_offset)[1]

    def measure(self, height: float) -> float:
        """Absolute pressure [Pa] read at ``height`` [m] above the field."""
        pressure = self.true_pressure(height)
        if not self.noisy:
            return pressure
        n = self._normals.next()
        return pressure + float(self._drift.advance(n[0:1])[0]) + self.spec.white * float(n[1])
