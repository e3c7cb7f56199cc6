"""Dryden turbulence: spectra against MIL-F-8785C, intensities, reproducibility; gusts."""
import math

import numpy as np
import pytest
from scipy.signal import welch

from heli_dynamics.turbulence import LEVELS, Dryden, dryden_psd, gusts_step, intensity, scales

DT, AIRSPEED, HEIGHT = 0.01, 10.0, 30.0


@pytest.fixture(scope='module')
def series():
    turbulence = Dryden(intensity('moderate'), 1.55, seed=7)
    return np.array([turbulence.step(DT, AIRSPEED, HEIGHT) for _ in range(400_000)])


@pytest.mark.parametrize('index, component', [(0, 'u'), (1, 'v'), (2, 'w')])
def test_psd_matches_the_analytic_spectrum(series, index, component):
    f, pxx = welch(series[:, index], fs=1 / DT, nperseg=8192)
    band = (f > 0.02) & (f < 5.0)
    # one-sided per Hz = 2 pi x one-sided per rad/s
    expected = 2 * math.pi * dryden_psd(component, 2 * math.pi * f[band], AIRSPEED, HEIGHT,
                                         intensity('moderate'))
    ratio = pxx[band] / expected
    # Welch with 97 averaged segments: each bin scatters ~10 %, so the band mean is within
    # a few per cent; 10 % bounds it, and any bin within a factor 1.5
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.10)
    assert np.all((ratio > 0.6) & (ratio < 1.6))


def test_sigma_matches_the_intensity(series):
    sigma_w = intensity('moderate')
    _, _, sigma_u, _ = scales(HEIGHT, sigma_w)
    # 4000 s of samples over L_u/V = 15 s correlation: ~260 independent samples, so the
    # standard deviation is known to ~5 %
    assert np.std(series[:, 0]) == pytest.approx(sigma_u, rel=0.12)
    assert np.std(series[:, 1]) == pytest.approx(sigma_u, rel=0.12)
    assert np.std(series[:, 2]) == pytest.approx(sigma_w, rel=0.08)
    assert sigma_w == pytest.approx(0.1 * LEVELS['moderate'])


def test_the_same_seed_gives_the_same_air_and_another_seed_other_air():
    def run(seed):
        turbulence = Dryden(1.5, 1.55, seed)
        return np.array([turbulence.step(0.005, 3.0, 5.0) for _ in range(5000)])
    assert np.array_equal(run(3), run(3))
    assert not np.allclose(run(3), run(4))


def test_hover_uses_the_floor_speed():
    a, b = Dryden(1.0, 1.55, 1), Dryden(1.0, 1.55, 1)
    assert np.array_equal([a.step(0.01, 0.0, 5.0) for _ in range(100)],
                          [b.step(0.01, 1.0, 5.0) for _ in range(100)])


def test_cosine_gust_shape():
    amplitude, length = np.array([[2.0, 0.0, -1.0]]), np.array([[10.0, 10.0, 5.0]])
    hold, distance = np.zeros(1), np.zeros(1)
    values, count = [], 1
    for _ in range(30):   # 1 m per step
        wind, turbulence = np.zeros(3), np.zeros(3)
        count = gusts_step(amplitude, length, hold, distance, count, 0.1, 10.0, wind,
                           turbulence)
        assert np.array_equal(wind, turbulence)
        values.append(wind)
    # u: (A/2)(1 - cos(pi x/d)) at x = 5 m is A/2; at x = 10 m the peak A
    assert values[4][0] == pytest.approx(1.0, abs=1e-12)
    assert values[9][0] == pytest.approx(2.0, abs=1e-12)
    assert values[19][0] == pytest.approx(0.0, abs=1e-12)
    assert values[4][2] == pytest.approx(-1.0, abs=1e-12)   # w: its own length of 5 m
    assert count == 0, 'the gust has passed after 2 lengths'


def test_passed_gusts_are_dropped_and_the_others_keep_their_order():
    amplitude = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    length = np.array([[50.0] * 3, [1.0] * 3, [50.0] * 3])
    hold, distance = np.array([0.0, 0.0, np.inf]), np.zeros(3)
    count = gusts_step(amplitude, length, hold, distance, 3, 0.5, 10.0, np.zeros(3),
                       np.zeros(3))     # 5 m flown: the 1-m gust has passed
    assert count == 2
    np.testing.assert_array_equal(amplitude[:2], [[1.0, 0.0, 0.0], [0.0, 0.0, 3.0]])
    np.testing.assert_array_equal(hold[:2], [0.0, np.inf])


def test_bad_intensities_are_refused():
    for level, sigma in (('stormy', 0.0), ('light', -1.0), ('light', math.nan)):
        with pytest.raises(ValueError):
            intensity(level, sigma)


def test_turbulence_rates_turn_with_the_flight_track():
    # one seed, one airspeed: the turbulence's own components are the same whichever way
    # the vehicle flies through the air; flying sideways (track east, nose north) its x axis
    # is east and its y axis south, so a pitch-type q_g (about y) acts as a roll of -q_g,
    # and flying rearward p_g and q_g change sign. Before issue 25 the rates went through
    # unturned while the linear gust turned (docs/air.md)
    from heli_dynamics.air import sample_air
    from heli_dynamics.model import still_air
    from heli_dynamics.states import quaternion_state

    def rates_and_gust(u, v):
        x = quaternion_state(np.zeros(11), 30.0)
        x[0], x[1] = u, v
        air, record = still_air(math.inf, 1.2), np.zeros(16)
        noise = np.random.default_rng(2).standard_normal(6)
        sample_air(x, 0.0, 0.0, False, np.zeros(8), noise, DT, 1.5, 1.55, 0.0, 0.0, air,
                   record)
        return air[3:6].copy(), air[0:3].copy()

    (p, q, r), (u_g, v_g, w_g) = rates_and_gust(10.0, 0.0)
    assert min(abs(p), abs(q), abs(r)) > 0.0
    side_rates, side_gust = rates_and_gust(0.0, 10.0)
    np.testing.assert_allclose(side_gust, (-v_g, u_g, w_g), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(side_rates, (-q, p, r), rtol=1e-12, atol=1e-15)
    back_rates, _ = rates_and_gust(-10.0, 0.0)
    np.testing.assert_allclose(back_rates, (-p, -q, r), rtol=1e-12, atol=1e-15)


def _discrete_deviations(dt, airspeed, height, sigma_w, span):
    """The stationary deviation of each of dryden_step's six outputs, exactly: the step is
    linear in its state and noise, so probing it gives s' = A s + B n and y = L s + M n, and
    the discrete Lyapunov equation P = A P A' + B B' the state's covariance."""
    import scipy.linalg

    from heli_dynamics.turbulence import dryden_step

    def probe(state, noise):
        state = np.array(state, dtype=float)
        return state, np.array(dryden_step(state, np.array(noise, dtype=float), dt, airspeed,
                                           height, sigma_w, span))

    a, ls = zip(*(probe(e, np.zeros(6)) for e in np.eye(8)))
    b, ms = zip(*(probe(np.zeros(8), e) for e in np.eye(6)))
    a, b, ls, ms = (np.array(m).T for m in (a, b, ls, ms))
    p = scipy.linalg.solve_discrete_lyapunov(a, b @ b.T)
    return np.sqrt(np.diag(ls @ p @ ls.T + ms @ ms.T))


def _specified_rate_deviations(airspeed, height, sigma_w, span):
    """sigma of q_g and r_g by MIL-F-8785C: the integrals over omega of
    (omega/V)^2 / (1 + (4b omega/(pi V))^2) Phi_w and (omega/V)^2 / (1 + (3b omega/(pi V))^2)
    Phi_v, with Phi = sigma^2 L/(pi V) (1 + 3 (L omega/V)^2)/(1 + (L omega/V)^2)^2."""
    from scipy.integrate import quad
    l_u, l_w, sigma_u, _ = scales(height, sigma_w)

    def phi(length, sigma, w):
        x = length * w / airspeed
        return sigma * sigma * length / (math.pi * airspeed) * (1 + 3 * x * x) / (1 + x * x) ** 2

    out = []
    for tau, length, sigma in ((4 * span / (math.pi * airspeed), l_w, sigma_w),
                               (3 * span / (math.pi * airspeed), l_u, sigma_u)):
        variance = quad(lambda w: (w / airspeed) ** 2 / (1 + (tau * w) ** 2)
                        * phi(length, sigma, w), 0.0, np.inf, limit=500)[0]
        out.append(math.sqrt(variance))
    return out


@pytest.mark.parametrize('dt', [0.0002, 0.005, 0.01, 0.02])
@pytest.mark.parametrize('airspeed', [1.0, 10.0, 30.0])
def test_every_component_has_its_specified_deviation_at_any_step(dt, airspeed):
    # the sim steps at 50 to 5000 Hz. Exact (no sampling error): u, v, w to 1e-9 of the
    # standard's sigma (the Lyapunov solve's rounding at 5000 Hz is 1e-12); q_g and r_g
    # within 1 % of the standard's integral (0.7 % at worst,
    # r_g at 30 m/s and 20 ms). Before issue 25 the low-pass of q_g and r_g took the new
    # sample as a zero-order hold: 1.3 % and 1.7 % low at 5 ms, 5.0 % and 6.6 % at 20 ms
    height, sigma_w, span = 30.0, intensity('moderate'), 1.55
    sigma = _discrete_deviations(dt, airspeed, height, sigma_w, span)
    _, _, sigma_u, _ = scales(height, sigma_w)
    np.testing.assert_allclose(sigma[:3], [sigma_u, sigma_u, sigma_w], rtol=1e-9)
    np.testing.assert_allclose(sigma[4:], _specified_rate_deviations(airspeed, height,
                                                                     sigma_w, span), rtol=0.01)
