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


def test_a_warm_day_keeps_the_pressure_and_thins_the_air():
    t0, p0, rho0 = isa(500.0, 0.0)
    t, p, rho = isa(500.0, 15.0)
    assert p == p0 and t == pytest.approx(t0 + 15.0, abs=1e-12)
    assert rho == pytest.approx(rho0 * t0 / t, rel=1e-14)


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
