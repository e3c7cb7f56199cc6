"""observation="estimate" (issue 40): the truth's observation of the navigation filter's
estimate, as a controller flying on odom/estimate sees the vehicle; the reward stays on
the truth.

Bounds, each with its reason:
* the estimate's observation against the truth's, every step of a 10-s calm hover: position
  error within 5 sigma of the drifts the filter cannot see (GNSS 0.7 m per horizontal axis,
  the barometer's 1 m: 3.5 m and 5 m), velocity within 0.5 m/s (ten times the GNSS velocity
  noise: the estimate's RMS is 0.04-0.07 m/s, docs/navigation.md), rates within 5 sigma of
  the gyro's turn-on bias plus its noise, attitude within 10 deg (the tilt error of a
  hover, 3-5 deg, docs/navigation.md, doubled);
* the LQR baseline flown on it holds the truth within the estimate's error: no crash, and
  the RMS hold error within 2 m (the drifts' 1.4-m sigma, with margin for 30-s episodes).
"""
import math

import gymnasium as gym
import numpy as np
import pytest
from batch_check import assert_batch_equals_single_envs
from gymnasium.utils.env_checker import check_env

import heli_gym  # noqa: F401  (registers the ids)
from heli_dynamics.sensors.imu import ImuSpec
from heli_gym.baseline import LqrPolicy
from heli_gym.evaluate import evaluate

ESTIMATE = {'observation': 'estimate'}


@pytest.mark.parametrize('env_id', ['heli_gym/Hover-v0', 'heli_gym/Track-v0'])
def test_gymnasiums_checker_passes_with_the_estimate(env_id):
    check_env(gym.make(env_id, **ESTIMATE).unwrapped)


def test_the_estimate_observes_the_truth_within_the_filters_errors():
    env = gym.make('heli_gym/Hover-v0', **ESTIMATE, start_position_sigma=0.0,
                   start_velocity_sigma=0.0)
    env.reset(seed=4)
    batch = env.unwrapped._batch
    imu = ImuSpec()
    worst = np.zeros(4)
    for _ in range(500):
        obs, *_ = env.step(np.zeros(4, dtype=np.float32))
        truth = batch.episodes.observe(batch.fleet.states)[0]
        d = obs.astype(float) - truth
        attitude = 2.0 * math.degrees(math.acos(min(1.0, abs(float(np.dot(obs[9:13], truth[9:13]))))))
        worst = np.maximum(worst, [np.abs(d[0:2]).max(), abs(d[2]), np.abs(d[3:6]).max(),
                                   attitude])
        assert np.abs(d[6:9]).max() < 5 * imu.gyro_turn_on_bias + 0.05
    print(f'largest: horizontal {worst[0]:.2f} m, vertical {worst[1]:.2f} m, velocity '
          f'{worst[2]:.3f} m/s, attitude {worst[3]:.2f} deg')
    assert worst[0] < 3.5 and worst[1] < 5.0 and worst[2] < 0.5 and worst[3] < 10.0


def test_the_estimate_follows_the_seed_and_the_batch_equals_single_envs():
    options = {**ESTIMATE, 'episode_seconds': 0.6, 'turbulence': 'light'}
    assert_batch_equals_single_envs(options, [40, 41], 80, seed=3)


def test_the_lqr_flown_on_the_estimate_holds_within_its_error():
    result = evaluate(LqrPolicy, 'heli_gym/Hover-v0', 3, seed=0, **ESTIMATE,
                      turbulence='moderate')
    print(result)
    assert result['crashes'] == 0 and result['rms_hold_error_m'] <= 2.0


@pytest.mark.parametrize('observation', ['sensors', 'estimate'])
def test_a_gnss_outage_keeps_the_last_fix_and_the_estimate_dead_reckons(observation):
    """gps_outage_start/_seconds: no fix for 5 s from 2 s. The sensors' observation keeps
    the last fix (measured at 1.8 s, released at 1.9 s), its age growing: 5.1 s at 6.9 s;
    out of the outage, as before it, at most 0.28 s (the 0.2-s fix period and the 0.1-s
    latency, read every 0.02 s); the estimate's stays finite and within 5 m of the truth
    (dead-reckoning 5 s on a filter whose velocity is good to 0.05 m/s)."""
    env = gym.make('heli_gym/Hover-v0', observation=observation, gps_outage_start=2.0,
                   gps_outage_seconds=5.0, start_position_sigma=0.0, start_velocity_sigma=0.0)
    env.reset(seed=1)
    batch = env.unwrapped._batch
    ages = []
    for _ in range(450):
        obs, _, terminated, _, _ = env.step(np.zeros(4, dtype=np.float32))
        assert np.all(np.isfinite(obs)) and not terminated
        if observation == 'sensors':
            ages.append(float(obs[6]))
        else:
            truth = batch.episodes.observe(batch.fleet.states)[0]
            assert np.abs(obs[0:3] - truth[0:3]).max() < 5.0
    if ages:
        t = np.arange(1, 451) / 50.0
        assert abs(ages[int(round(6.9 * 50)) - 1] - 5.1) < 1e-4
        assert max(a for a, tt in zip(ages, t) if 0.4 <= tt < 2.0 or tt >= 7.2) <= 0.28 + 1e-4
