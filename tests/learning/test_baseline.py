"""The LQR hold as a policy of the environments' observation, and `heli evaluate`."""
import json
import math
import subprocess

import numpy as np
import pytest

from conftest import executable
from heli_gym.baseline import LqrPolicy
from heli_gym.evaluate import evaluate


def test_the_lqr_holds_the_hover_of_the_env():
    # from the seeded start offsets (0.5 m, 0.2 m/s per axis) the hold brings the vehicle
    # back to its target and keeps it there in calm air: a 30-s episode without a crash,
    # the last 10 s within 0.1 m (the LQR's own closed loop settles in a few seconds)
    figures = evaluate(LqrPolicy, 'heli_gym/Hover-v0', 2, seed=5)
    assert figures['crashes'] == 0
    assert figures['max_hold_error_m'] < 2.0 and figures['rms_hold_error_m'] < 0.5
    env_errors = []
    import gymnasium as gym
    env = gym.make('heli_gym/Hover-v0')
    policy = LqrPolicy(env.unwrapped.config)
    obs, _ = env.reset(seed=5)
    for _ in range(1500):
        obs, _, terminated, truncated, _ = env.step(policy.act(obs))
        env_errors.append(float(np.linalg.norm(obs[0:3])))
        assert not terminated
    assert max(env_errors[-500:]) < 0.1


def test_the_lqr_baseline_flies_the_setpoint_steps_and_refuses_the_track():
    # 30-s episodes with a step of up to 3 m and 90 deg every 5 s: flown towards a carrot
    # at most 2 m off, no crash in calm air; the track has no reference in the hold law
    from heli_gym.config import make_config
    figures = evaluate(LqrPolicy, 'heli_gym/Setpoint-v0', 2, seed=0)
    assert figures['crashes'] == 0 and figures['rms_hold_error_m'] < 2.0
    with pytest.raises(ValueError, match='not track'):
        LqrPolicy(make_config(task='track'))


def test_heli_evaluate_prints_the_figures_and_refuses_bad_input():
    heli = str(executable('heli_tools', 'heli'))
    run = subprocess.run([heli, 'evaluate', 'lqr', '--episodes', '1', '--json'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    figures = json.loads(run.stdout)
    assert set(figures) >= {'mean_return', 'rms_hold_error_m', 'max_hold_error_m',
                            'control_effort', 'crashes'}
    assert figures['crashes'] == 0 and math.isfinite(figures['mean_return'])
    run = subprocess.run([heli, 'evaluate', 'lqr', '--episodes', '1', '--json', '--option',
                          'turbulence=moderate', '--option', 'servos=false'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)['options'] == {'turbulence': 'moderate', 'servos': False}
    for argv, says in ((['weights.bin'], 'cannot read the policy file'),
                       (['lqr', '--env', 'CartPole-v1'], 'unknown environment'),
                       (['lqr', '--env', 'heli_gym/Track-v0'], 'not track'),
                       (['lqr', '--episodes', '0'], 'episodes'),
                       (['lqr', '--option', 'turbulence'], 'KEY=VALUE'),
                       (['lqr', '--option', 'tsak=hover'], "unknown option 'tsak'"),
                       (['lqr', '--option', 'altitude=1e9'], 'altitude must be')):
        run = subprocess.run([heli, 'evaluate', *argv], capture_output=True, text=True,
                             timeout=120)
        assert run.returncode == 2 and says in run.stderr, run.stderr
        assert 'Traceback' not in run.stderr


@pytest.mark.parametrize('servos', [True, False])
def test_the_policy_answers_within_the_action_space(servos):
    from heli_gym.config import make_config
    policy = LqrPolicy(make_config(servos=servos))
    obs = np.zeros(13, dtype=np.float32)
    obs[9] = 1.0
    obs[0:3] = (30.0, -30.0, 30.0)          # far off: the sticks saturate
    action = policy.act(obs)
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
