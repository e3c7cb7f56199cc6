"""Domain randomization (issue 28): each episode's vehicle drawn from a campaign spec's
distributions, from the episode's seed; the batch equal to single envs; specs that
cannot be read or flown refused with the reason."""
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from batch_check import assert_batch_equals_single_envs

import heli_gym  # noqa: F401  (registers the ids)
from heli_control.campaign.spec import load
from heli_dynamics import labels

#: The example campaign: mass, inertias, K_beta, tau_e, CG height, servo bandwidth, wind.
SPEC = str(Path(__file__).resolve().parents[2] / 'config' / 'campaign-hover.yaml')
SHORT = {'episode_seconds': 1.0, 'randomize': SPEC}


def _fleet(env):
    return env.unwrapped._batch.fleet


def test_each_episode_draws_its_vehicle_from_the_spec_and_its_seed():
    spec = load(SPEC)
    bounds = {d.name: (d.low, d.high) for d in spec.uncertain}
    env = gym.make('heli_gym/Hover-v0', **SHORT)
    masses = []
    for seed in range(12):
        env.reset(seed=seed)
        fleet = _fleet(env)
        params = fleet._params[0]
        low, high = bounds['m']
        assert low <= params.m <= high and bounds['K_beta'][0] <= params.K_beta <= bounds['K_beta'][1]
        assert params.tau_e in (0.08, 0.1, 0.12)
        assert 20.0 <= fleet.servos[0].spec.wn <= 50.0
        masses.append(params.m)
    assert len(set(masses)) == 12               # a new vehicle every episode
    env.reset(seed=3)
    again = _fleet(env)._params[0]
    env.reset(seed=3)
    assert _fleet(env)._params[0] == again      # the seed repeats the draw


def test_a_drawn_vehicle_starts_in_its_own_trim():
    # no start offsets: the vehicle is its own hover trim (in its drawn wind), which the
    # nominal trim is not; the actions stay about the nominal trim
    env = gym.make('heli_gym/Hover-v0', randomize=SPEC, start_position_sigma=0.0,
                   start_velocity_sigma=0.0)
    env.reset(seed=5)
    fleet = _fleet(env)
    state = fleet.states[0]
    assert not np.allclose(state[labels.ATTITUDE], fleet.trim_state[labels.ATTITUDE])
    # trimmed: at rest in the air, a control step under its own trim sticks moves it by
    # less than a millimetre
    fleet.hold(fleet.inputs.copy())
    fleet.advance()
    assert np.linalg.norm(fleet.states[0, labels.POSITION_NED] - state[labels.POSITION_NED]) < 1e-3


def test_the_randomized_batch_flies_as_single_envs_step_for_step():
    assert_batch_equals_single_envs(SHORT, [30, 31, 32], 80, seed=4)


def test_a_spec_that_cannot_be_read_or_flown_is_refused_with_the_reason(tmp_path):
    heavy = tmp_path / 'heavy.yaml'
    heavy.write_text('name: heavy\nruns: 1\nuncertain:\n  m: {distribution: uniform, '
                     'low: 30.0, high: 60.0}\n')
    secret = tmp_path / 'secret.yaml'
    secret.write_text('password: hunter2\n')
    cases = [(str(tmp_path / 'none.yaml'), 'cannot read the spec'),
             (str(heavy), 'cannot be flown'), (str(secret), 'unknown keys'),
             (5, 'randomize must be the path')]
    for value, says in cases:
        with pytest.raises(ValueError, match=says) as err:
            gym.make('heli_gym/Hover-v0', randomize=value)
        assert 'hunter2' not in str(err.value)
    with pytest.raises(ValueError, match='flies without them'):
        gym.make('heli_gym/Hover-v0', randomize=SPEC, servos=False)
