"""Downward rangefinder at the CG: the slant range to the flat ground along the body's
down axis, the nearest return inside its beam, with noise; out of range per REP 117
(+Inf beyond the maximum or with no return, -Inf below the minimum).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .noise import NormalStream

INFRARED, ULTRASOUND = 'infrared', 'ultrasound'


@dataclass(frozen=True)
class RangeSpec:
    """Rangefinder parameters: a small lidar (Garmin LIDAR-Lite v3 class, datasheet
    figures; see docs/sensors.md)."""

    min_range: float = 0.05        # m
    max_range: float = 40.0        # m
    field_of_view: float = 0.008   # rad, full beam width
    noise: float = 0.025           # m, 1 sigma
    kind: str = INFRARED           # radiation type: infrared (lidar) or ultrasound (sonar)


def slant_range(height: float, cos_tilt: float, half_beam: float) -> float:
    """Nearest ground return [m] inside a beam of half-angle ``half_beam`` [rad] pointing
    along the body's down axis, tilted from the vertical by acos(``cos_tilt``), at
    ``height`` [m] above the ground; +Inf when the whole beam misses it."""
    tilt = math.acos(max(-1.0, min(1.0, cos_tilt)))
    nearest = max(tilt - half_beam, 0.0)
    if nearest >= 0.5 * math.pi or height < 0.0:
        return math.inf
    return height / math.cos(nearest)


class Rangefinder:
    """One rangefinder; with ``noisy`` False it reads the true slant range."""

    def __init__(self, spec: RangeSpec, rng: np.random.Generator, noisy: bool):
        if not 0.0 < spec.min_range < spec.max_range:
            raise ValueError(f'rangefinder needs 0 < min_range < max_range, got '
                             f'{spec.min_range} and {spec.max_range} m')
        self.spec, self.noisy = spec, noisy
        self._normals = NormalStream(rng, 1)

    def measure(self, height: float, cos_tilt: float) -> float:
        """Range [m] at ``height`` [m] with the body down axis at acos(cos_tilt) from the
        vertical; +Inf out of range or without a return, -Inf too close."""
        spec = self.spec
        distance = slant_range(height, cos_tilt, 0.5 * spec.field_of_view)
        if self.noisy and math.isfinite(distance):
            distance += spec.noise * float(self._normals.next()[0])
        if distance > spec.max_range:
            return math.inf
        if distance < spec.min_range:
            return -math.inf
        return distance
