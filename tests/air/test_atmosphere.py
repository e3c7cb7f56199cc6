"""ISA troposphere against the US Standard Atmosphere 1976 tables, and the parameter sets'
densities."""
import math

import pytest

from heli_dynamics.params import load_params
from heli_dynamics.physics.atmosphere import density_altitude, isa

# US Standard Atmosphere 1976, geometric altitude [m]: T [K], p [Pa], rho [kg/m^3] as
# tabulated to 5 significant figures (NOAA-S/T 76-1562, Table I)
TABLE = [(0.0, 288.15, 101325.0, 1.2250), (500.0, 284.90, 95461.0, 1.1673),
         (1000.0, 281.65, 89876.0, 1.1117), (2000.0, 275.15, 79501.0, 1.0066),
         (5000.0, 255.68, 54048.0, 0.73643), (10000.0, 223.25, 26500.0, 0.41351)]


@pytest.mark.parametrize('altitude, temperature, pressure, density', TABLE)
def test_isa_matches_the_standard_table(altitude, temperature, pressure, density):
    t, p, rho = isa(altitude, 0.0)
    # the table's 5 significant figures: half a unit in the last place, relative ~5e-5
    assert t == pytest.approx(temperature, abs=0.006)
    assert p == pytest.approx(pressure, rel=6e-5)
    assert rho == pytest.approx(density, rel=6e-5)


# above the troposphere (issue 25: the pressure was held at its 11 km value, 22 632 Pa at
# 12 km): the same table, to 5 significant figures
STRATOSPHERE = [(12000.0, 216.65, 19399.0, 0.31194), (15000.0, 216.65, 12112.0, 0.19476),
                (20000.0, 216.65, 5529.3, 0.088910)]


@pytest.mark.parametrize('altitude, temperature, pressure, density', STRATOSPHERE)
def test_isa_matches_the_standard_table_in_the_isothermal_layer(altitude, temperature,
                                                                pressure, density):
    t, p, rho = isa(altitude, 0.0)
    assert t == pytest.approx(temperature, abs=0.006)
    assert p == pytest.approx(pressure, rel=6e-5)
    assert rho == pytest.approx(density, rel=6e-5)


@pytest.mark.parametrize('offset', [-30.0, 0.0, 15.0, 40.0])
@pytest.mark.parametrize('altitude', [0.0, 1500.0, 9000.0, 14000.0])
def test_the_pressure_is_hydrostatic_on_any_day(altitude, offset):
    # dp/dH = -rho g0 in geopotential height H (the ISA's own equation) with the day's
    # density; before issue 25 a +15 K day kept the standard pressure and gave 1.0525 of
    # rho g0. A central difference over +-1 m: error ~1e-10 relative, so 1e-7
    from heli_dynamics.physics.atmosphere import EARTH_RADIUS, G0

    def geometric(h):
        return EARTH_RADIUS * h / (EARTH_RADIUS - h)

    h = EARTH_RADIUS * altitude / (EARTH_RADIUS + altitude)
    slope = (isa(geometric(h + 1.0), offset)[1] - isa(geometric(h - 1.0), offset)[1]) / 2.0
    assert -slope == pytest.approx(isa(altitude, offset)[2] * G0, rel=1e-7)


def test_on_a_warm_day_the_vehicle_is_higher_than_its_pressure_altitude():
    # the same sea-level pressure; a hydrostatic layer's thickness scales with its mean
    # temperature, so 1000 m up on a +15 K day (mean 299.9 K) the pressure is that of the
    # standard day at z with z / (288.15 - 0.00325 z) = 1000 / 299.9, about 950.5 m: the
    # altimeter reads 49.5 m low (0.2 %: the arithmetic against the log mean temperature)
    from scipy.optimize import brentq
    assert isa(0.0, 15.0)[1] == isa(0.0, 0.0)[1] == 101325.0
    warm = isa(1000.0, 15.0)[1]
    reads = brentq(lambda z: isa(z, 0.0)[1] - warm, 0.0, 2000.0, xtol=1e-9)
    expected = brentq(lambda z: z * 299.9 - 1000.0 * (288.15 - 0.00325 * z), 0.0, 2000.0)
    assert 1000.0 - reads == pytest.approx(1000.0 - expected, rel=0.002)


def test_the_paper_density_is_its_field_elevation():
    params = load_params('paper')
    # the paper's 1.1446 kg/m^3 (established in docs/paper-comparison.md) at 701.6 m
    assert params.rho == pytest.approx(1.1446, rel=1e-12)
    assert params.field_elevation == pytest.approx(density_altitude(1.1446), abs=1e-9)
    assert 700.0 < params.field_elevation < 703.0


def test_density_follows_the_altitude_in_the_sim():
    import numpy as np

    from heli_dynamics.air import Air
    from heli_dynamics.model import DENSITY, XCellModel, still_air
    from heli_dynamics.states import quaternion_state
    model = XCellModel(load_params('gavrilets'))
    x = quaternion_state(np.zeros(model.n_states), 1000.0)
    air = Air(model.params).sample(x, 0.005)
    assert air[DENSITY] == isa(1000.0, 0.0)[2]
    # thrust at the same pitch and inflow ratio scales with the density
    low = model.loads_quaternion(x, [0.1, 0.1, 0.0, 0.0], still_air(0.0, isa(0.0, 0.0)[2]))
    high = model.loads_quaternion(x, [0.1, 0.1, 0.0, 0.0], air)
    ratio = isa(1000.0, 0.0)[2] / isa(0.0, 0.0)[2]
    assert high.main_rotor.thrust / low.main_rotor.thrust == pytest.approx(ratio, rel=1e-12)
    assert math.isclose(high.main_rotor.c_t, low.main_rotor.c_t, rel_tol=1e-12)


def test_a_trim_at_altitude_has_the_density_there():
    from heli_dynamics.condition import FlightCondition
    from heli_dynamics.model import DENSITY, XCellModel
    from heli_dynamics.trim import find_trim
    model = XCellModel(load_params('paper'))
    trim = find_trim(model, FlightCondition.hover().with_air(altitude=300.0))
    assert trim.success and trim.air[DENSITY] == isa(model.params.field_elevation + 300.0, 0.0)[2]
    assert find_trim(model, FlightCondition.hover()).air[DENSITY] == pytest.approx(1.1446, rel=1e-12)
