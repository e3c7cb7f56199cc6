"""observation="sensors" (issue 28): the suite's IMU, GNSS, barometer and magnetometer
as the learner's observation, seeded per episode, judged against the truth."""
import math

import gymnasium as gym
import numpy as np
import pytest
from batch_check import assert_batch_equals_single_envs
from gymnasium.utils.env_checker import check_env

import heli_gym  # noqa: F401  (registers the ids)
from heli_dynamics import labels
from heli_dynamics.sensors.gnss import GnssSpec
from heli_dynamics.sensors.imu import ImuSpec

SENSORS = {'observation': 'sensors'}


@pytest.mark.parametrize('env_id', ['heli_gym/Hover-v0', 'heli_gym/Track-v0'])
def test_gymnasiums_checker_passes_with_the_sensors(env_id):
    check_env(gym.make(env_id, **SENSORS).unwrapped)


def test_the_sensors_read_the_truth_within_their_errors():
    # 10 s of a calm hover at the trim; each reading against the truth it measures, with
    # bounds of 5 sigma of the sensor's own error budget (docs/sensors.md's models)
    env = gym.make('heli_gym/Hover-v0', **SENSORS, start_position_sigma=0.0,
                   start_velocity_sigma=0.0)
    obs, _ = env.reset(seed=2)
    batch = env.unwrapped._batch
    gnss, imu = GnssSpec(), ImuSpec()
    horizontal = 5 * math.hypot(gnss.horizontal_white, gnss.horizontal_drift)
    vertical = 5 * math.hypot(gnss.vertical_white, gnss.vertical_drift)
    ages, fields = [], []
    for _ in range(500):
        obs, *_ = env.step(np.zeros(4, dtype=np.float32))
        x = batch.fleet.states[0]
        truth = batch.episodes.observe(batch.fleet.states)[0]
        # the GNSS error: the heading axes are NED here (heading 0); 0.5 s of latency
        # and age at a few cm/s moves the vehicle by centimetres only
        error = obs[0:3] - (x[labels.POSITION_NED] - batch.episodes.targets[0])
        assert np.all(np.abs(error[0:2]) < horizontal) and abs(error[2]) < vertical
        ages.append(obs[6])
        rate_bias = 5 * math.hypot(imu.gyro_turn_on_bias, 0.01)
        assert np.all(np.abs(obs[7:10] - truth[6:9]) < rate_bias)
        # the accelerometer against gravity's reaction in hover: |f| near g
        assert abs(np.linalg.norm(obs[10:13]) - 9.81) < 5 * imu.accel_turn_on_bias + 0.5
        assert abs(obs[13] - truth[9]) < 0.01 and obs[13] > 0.9   # the IMU's attitude
        fields.append(np.linalg.norm(obs[18:21]))
        up = -x[labels.POSITION_NED][2] + batch.episodes.targets[0, 2]
        assert abs(obs[17] - up) < 5 * 1.0 + 0.1      # the baro's 12 Pa drift: about 1 m
    # fixes come at 5 Hz after their 0.1 s latency: the age is 0.1 to 0.3 s once flying
    assert min(ages[20:]) >= gnss.latency - 1e-6 and max(ages[20:]) <= 0.3 + 1e-6
    # the Earth's field at the origin (Cambridge MA, IGRF-14): about 51 uT, steady
    assert 40.0 < np.mean(fields) < 60.0 and np.std(fields) < 1.0


def test_the_sensor_noise_follows_the_seed_and_the_batch_equals_single_envs():
    options = {**SENSORS, 'episode_seconds': 0.6, 'turbulence': 'light'}
    assert_batch_equals_single_envs(options, [40, 41], 80, seed=3)
    other = gym.make('heli_gym/Hover-v0', **options)
    first, _ = other.reset(seed=40)
    again, _ = other.reset(seed=40)
    third, _ = other.reset(seed=99)
    assert np.array_equal(first, again) and not np.array_equal(first, third)


def test_a_policy_of_the_other_observation_is_refused(tmp_path):
    from heli_control import mlp
    from heli_gym.evaluate import evaluate, policy_of
    assert gym.make('heli_gym/Hover-v0', **SENSORS).observation_space.shape == (21,)
    rng = np.random.default_rng(0)
    layers = [(rng.normal(0, 0.01, (4, 13)), np.zeros(4))]
    mlp.save(tmp_path / 'truth.npz', layers, 'tanh', np.zeros(13), np.ones(13), 10.0,
             np.zeros(4), np.ones(4), 50.0, 10.0, 'a test')
    with pytest.raises(ValueError, match='flies on the truth observation, the env gives the sensors'):
        evaluate(policy_of(str(tmp_path / 'truth.npz')), 'heli_gym/Hover-v0', 1, **SENSORS)
