"""The ISA: the troposphere and the isothermal layer above it (US Standard Atmosphere
1976, its first two layers, to 20 km geopotential).

Constants as JSBSim's FGAtmosphere/FGStandardAtmosphere (see docs/air.md): R = R*/M_air
with R* = 8.31432 J/(mol K) and M_air = 28.9645 g/mol, T0 288.15 K, p0 101325 Pa,
lapse rate 6.5 K/km to 11 km, then 216.65 K to 20 km, g0 9.80665 m/s^2, geopotential
radius 6 356 766 m.

A temperature offset dT shifts the whole temperature profile; the pressure follows the
hydrostatic equation dp/dH = -rho g0 with that day's temperature from the standard 101325 Pa
at mean sea level (as the ISA itself is derived), so a barometric altimeter shows the
real non-standard-day error: on a warm day the pressure falls more slowly with height and
the vehicle is higher than its pressure altitude.
"""
from __future__ import annotations

import math

from ..jit import hot

R_AIR = 8.31432 / 0.0289645     # specific gas constant of dry air [J/(kg K)]
T0 = 288.15                     # sea-level temperature [K]
P0 = 101325.0                   # sea-level pressure [Pa]
LAPSE = 0.0065                  # temperature lapse rate [K/m]
G0 = 9.80665                    # standard gravity [m/s^2]
EARTH_RADIUS = 6356766.0        # radius of the geopotential altitude [m]
EXPONENT = G0 / (R_AIR * LAPSE)  # 5.25588
RHO0 = P0 / (R_AIR * T0)        # 1.2250 kg/m^3
#: The troposphere's geopotential top [m].
TROPOPAUSE = 11000.0
#: The isothermal layer's geopotential top [m]; altitudes above it are held at it.
STRATOSPHERE_TOP = 20000.0
#: Altitudes [m] the atmosphere is evaluated for (field elevation plus height).
ALTITUDE_RANGE = (-1000.0, 20000.0)


@hot
def geopotential(altitude: float) -> float:
    """Geopotential altitude [m] of a geometric altitude [m] above mean sea level."""
    return EARTH_RADIUS * altitude / (EARTH_RADIUS + altitude)


@hot
def isa(altitude: float, temperature_offset: float) -> tuple[float, float, float]:
    """Temperature [K], pressure [Pa] and density [kg/m^3] at a geometric altitude [m]
    above mean sea level on a day ``temperature_offset`` [K] warmer than standard."""
    h = min(geopotential(altitude), STRATOSPHERE_TOP)
    sea_level = T0 + temperature_offset
    temperature = sea_level - LAPSE * min(h, TROPOPAUSE)
    pressure = P0 * (temperature / sea_level) ** EXPONENT
    if h > TROPOPAUSE:
        pressure *= math.exp(-G0 * (h - TROPOPAUSE) / (R_AIR * temperature))
    return temperature, pressure, pressure / (R_AIR * temperature)


def density_altitude(density: float) -> float:
    """The geometric altitude [m] where the standard day (dT = 0) has this density [kg/m^3]."""
    h = (T0 / LAPSE) * (1.0 - (density / RHO0) ** (1.0 / (EXPONENT - 1.0)))
    return EARTH_RADIUS * h / (EARTH_RADIUS - h)


def speed_of_sound(temperature: float) -> float:
    """Speed of sound [m/s] at a temperature [K] (ratio of specific heats 1.4)."""
    return math.sqrt(1.4 * R_AIR * temperature)
