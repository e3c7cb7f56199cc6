"""IMU noise against its parameters: white-noise density and bias random walk read back
from the overlapping Allan deviation (allantools) of long generated series, the
Gauss-Markov bias's settled deviation and correlation, saturation and the truth mode."""
import math

import allantools
import numpy as np
import pytest

from heli_dynamics.sensors.imu import Imu, ImuSpec
from heli_dynamics.sensors.noise import Bias

RATE = 100.0
#: White noise and a rate random walk an order of magnitude apart, so both regions of the
#: Allan curve are long: sigma^2(tau) = N^2 / tau + K^2 tau / 3, crossing at
#: tau = sqrt(3) N / K = 0.17 s.
WALK_SPEC = ImuSpec(gyro_noise_density=1e-3, gyro_bias_walk=1e-2, gyro_bias_tau=math.inf,
                    gyro_turn_on_bias=0.0, accel_noise_density=2e-3, accel_bias_walk=2e-2,
                    accel_bias_tau=math.inf, accel_turn_on_bias=0.0)
ZERO, LEVEL = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])


def _series(spec, samples, seed):
    imu = Imu(spec, 1.0 / RATE, np.random.default_rng(seed), noisy=True)
    readings = [imu.measure(ZERO, ZERO, LEVEL) for _ in range(samples)]
    return np.array([r[0] for r in readings]), np.array([r[1] for r in readings])


def _fit_allan(series):
    """(N, K) of sigma^2 = N^2/tau + K^2 tau/3 fitted to the Allan variance of each axis
    (relative least squares over tau from 0.02 to 200 s), averaged over the three axes."""
    taus = np.logspace(math.log10(0.02), math.log10(200.0), 25)
    fits = []
    for axis in range(3):
        tau, adev, _, _ = allantools.oadev(series[:, axis], rate=RATE, data_type='freq',
                                           taus=taus)
        design = np.column_stack([1.0 / tau, tau / 3.0]) / adev[:, None] ** 2
        coef, *_ = np.linalg.lstsq(design, np.ones_like(tau), rcond=None)
        fits.append(coef)
    return np.sqrt(np.mean(fits, axis=0))


@pytest.fixture(scope='module')
def walk_series():
    return _series(WALK_SPEC, 200_000, seed=3)   # 2000 s at 100 Hz


def test_allan_deviation_gives_back_the_white_noise_density(walk_series):
    gyro, accel = walk_series
    # 2000 s: at tau <= 0.1 s the overlapping estimate averages 20 000 clusters per axis,
    # so N comes back to about 1 %; 5 % bounds it with the fit's leakage from K
    assert _fit_allan(gyro)[0] == pytest.approx(WALK_SPEC.gyro_noise_density, rel=0.05)
    assert _fit_allan(accel)[0] == pytest.approx(WALK_SPEC.accel_noise_density, rel=0.05)


def test_allan_deviation_gives_back_the_bias_random_walk(walk_series):
    gyro, accel = walk_series
    # the random-walk region is read at tau from 1 to 200 s (10 to 2000 clusters): each
    # axis's K scatters by about 10-15 %, the mean of three by under 10 %; 20 % bounds it
    assert _fit_allan(gyro)[1] == pytest.approx(WALK_SPEC.gyro_bias_walk, rel=0.20)
    assert _fit_allan(accel)[1] == pytest.approx(WALK_SPEC.accel_bias_walk, rel=0.20)


def test_default_white_noise_densities_come_back():
    spec = ImuSpec()
    gyro, accel = _series(spec, 50_000, seed=5)
    for series, density in ((gyro, spec.gyro_noise_density), (accel, spec.accel_noise_density)):
        tau, adev, _, _ = allantools.oadev(series[:, 0], rate=RATE, data_type='freq',
                                           taus=np.array([0.01, 0.02, 0.05]))
        # white noise dominates below 1 s for the defaults (their bias is a Gauss-Markov
        # process of 300-1000 s); 50 000 samples give the ADEV to about 1 %, so 5 %
        assert np.mean(adev * np.sqrt(tau)) == pytest.approx(density, rel=0.05)


def test_gauss_markov_bias_settles_at_its_deviation_and_correlation():
    period, tau, walk = 0.1, 20.0, 0.3
    rng = np.random.default_rng(11)
    bias = Bias(0.0, walk * np.ones(2000), tau, period, np.zeros(2000))
    values = np.array([bias.advance(rng.standard_normal(2000)).copy() for _ in range(600)])
    settled = walk * math.sqrt(tau / 2.0)
    # 2000 independent chains after 3 tau (variance within 0.25 % of settled): the sample
    # deviation is known to 1.6 %, so 5 %
    assert np.std(values[-1]) == pytest.approx(settled * math.sqrt(1 - math.exp(-2 * 60 / tau)),
                                               rel=0.05)
    lag = int(tau / period)   # one correlation time: the correlation is 1/e
    corr = np.corrcoef(values[-1 - lag], values[-1])[0, 1]
    assert corr == pytest.approx(math.exp(-1.0), abs=0.05)
    assert Bias.sigma(0.0, walk, tau) == pytest.approx(settled)


def test_readings_saturate_at_the_full_scale():
    spec = ImuSpec()
    imu = Imu(spec, 0.01, np.random.default_rng(0), noisy=True)
    rates, accel, _ = imu.measure(np.array([100.0, -100.0, 0.0]), np.array([0.0, 0.0, -500.0]),
                                  LEVEL)
    assert rates[0] == spec.gyro_range and rates[1] == -spec.gyro_range
    assert accel[2] == -spec.accel_range


def test_without_noise_the_imu_reads_the_truth():
    imu = Imu(ImuSpec(), 0.01, np.random.default_rng(0), noisy=False)
    rates, accel, attitude = imu.measure([0.1, 0.2, 0.3], [1.0, 2.0, -9.8], LEVEL)
    assert rates.tolist() == [0.1, 0.2, 0.3] and accel.tolist() == [1.0, 2.0, -9.8]
    assert attitude.tolist() == LEVEL.tolist()


def test_attitude_error_has_its_configured_deviation():
    spec = ImuSpec()
    angles = []
    for seed in range(4000):   # independent IMUs: the error starts settled
        q = Imu(spec, 0.01, np.random.default_rng(seed), noisy=True).measure(ZERO, ZERO, LEVEL)[2]
        assert float(q @ q) == pytest.approx(1.0, abs=1e-12)
        angles.append(2.0 * q[1:4] / q[0])   # small rotation vector of the error
    # 4000 samples give a deviation to about 1.1 %; 5 %
    np.testing.assert_allclose(np.std(angles, axis=0), spec.attitude_sigma, rtol=0.05)


def test_the_turn_on_bias_is_constant_for_the_run():
    # PX4's IMU model (docs/sensors.md) adds the turn-on bias as a constant; before issue
    # 25 it was the Gauss-Markov state's start and faded to exp(-900/300) = 0.05 of itself
    period, tau, turn_on = 0.01, 300.0, 0.0087
    start = np.random.default_rng(3).standard_normal(500)
    alone = Bias(turn_on, 0.0, tau, period, start)                 # no drift at all
    for _ in range(9):
        alone.series(np.zeros((10_000, 500)))                       # 900 s in blocks
    np.testing.assert_array_equal(alone.value, turn_on * start)     # exact: nothing decays
    # with the drift, the spread after 900 s is the turn-on and the (nearly settled) drift
    # together, which is what the IMU's reported covariance counts: 500 chains give the
    # deviation to about 3 %, so 10 %
    walk = 1e-4
    both = Bias(turn_on, walk * np.ones(500), tau, period, start)
    rng = np.random.default_rng(4)
    for _ in range(9):
        both.series(rng.standard_normal((10_000, 500)))
    drift = walk * math.sqrt(tau / 2.0) * math.sqrt(1.0 - math.exp(-2.0 * 900.0 / tau))
    assert np.std(both.value) == pytest.approx(math.hypot(turn_on, drift), rel=0.10)
