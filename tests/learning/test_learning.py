"""Learning with stable-baselines3 (issue 28): the VecEnv adapter, a short training run
of ``heli train``, the exported policy file against SB3's own prediction, and
``heli evaluate`` of a policy file."""
import json
import subprocess

import gymnasium as gym
import numpy as np
import pytest

import heli_gym  # noqa: F401  (registers the ids)
from conftest import executable
from heli_control.mlp import MlpPolicy
from heli_control.ros.policy_node import installed_policy
from heli_gym.evaluate import evaluate, policy_of

sb3 = pytest.importorskip('stable_baselines3', reason='the training extra (scripts/setup --train)')


def _pair(n: int, **options):
    from heli_gym.sb3 import Sb3VecEnv
    make = lambda: gym.make_vec('heli_gym/Hover-v0', num_envs=n,  # noqa: E731
                                vectorization_mode='vector_entry_point', **options).unwrapped
    return make(), Sb3VecEnv(make())


def test_the_adapter_steps_as_the_batch_with_sb3s_conventions():
    # short episodes (0.5 s = 25 steps) so that truncations come within the test; vehicle
    # 0 holds full lateral cyclic, which rolls it past the crash tilt first
    batch, adapter = _pair(3, episode_seconds=0.5)
    adapter.seed(7)
    np.testing.assert_array_equal(adapter.reset(), batch.reset(seed=7)[0])
    rng = np.random.default_rng(1)
    ended = {'terminated': 0, 'truncated': 0}
    for _ in range(60):
        actions = rng.uniform(-0.3, 0.3, (3, 4)).astype(np.float32)
        actions[0] = (0.0, 0.0, 1.0, 0.0)
        obs, rewards, terminated, truncated, infos = batch.step(actions)
        adapter.step_async(actions)
        a_obs, a_rewards, dones, a_infos = adapter.step_wait()
        np.testing.assert_array_equal(a_obs, obs)
        np.testing.assert_allclose(a_rewards, rewards, rtol=1e-6)    # float32 of SB3's buffer
        np.testing.assert_array_equal(dones, terminated | truncated)
        for i in range(3):
            if dones[i]:
                np.testing.assert_array_equal(a_infos[i]['terminal_observation'],
                                              infos['final_obs'][i])
                assert a_infos[i]['TimeLimit.truncated'] == bool(truncated[i])
                ended['truncated' if truncated[i] else 'terminated'] += 1
            else:
                assert a_infos[i] == {}
    assert ended['truncated'] > 0 and ended['terminated'] > 0, ended
    assert adapter.env_is_wrapped(gym.Wrapper) == [False] * 3
    assert adapter.get_attr('config') == [batch.config] * 3
    with pytest.raises(AttributeError, match='cannot be set'):
        adapter.set_attr('config', None)


def test_sb3_checks_pass_and_a_seed_repeats_the_rollout():
    from stable_baselines3.common.vec_env import VecCheckNan
    _, adapter = _pair(2)
    checked = VecCheckNan(adapter, raise_exception=True)
    runs = []
    for _ in range(2):
        checked.seed(11)
        rows = [checked.reset()]
        for k in range(30):
            checked.step_async(np.full((2, 4), 0.05 * (k % 3 - 1), dtype=np.float32))
            rows.append(checked.step_wait()[0])
        runs.append(np.array(rows))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_a_short_training_run_exports_the_policy_sb3_learned(tmp_path):
    # a smoke run of PPO through the adapter (one rollout of 4 x 256 steps and its
    # update; 2-s episodes, so that some end and the curve has points), then the
    # exported numpy policy against SB3's deterministic prediction on observations of a
    # flight: float32 (torch) against float64 (numpy) arithmetic
    from stable_baselines3 import PPO

    from heli_gym.train import train
    summary = train('heli_gym/Hover-v0', 'ppo', 1024, tmp_path, seed=3, num_envs=4,
                    progress=False, episode_seconds=2.0)
    assert summary['steps'] == 1024
    assert {'policy.npz', 'model.zip', 'progress.csv', 'learning_curve.png',
            'train.json'} <= set(summary['files'])
    policy = MlpPolicy(tmp_path / 'policy.npz')
    assert 'heli train' in policy.provenance and policy.control_rate == 50.0
    model = PPO.load(tmp_path / 'model.zip', device='cpu')
    env = gym.make('heli_gym/Hover-v0')
    obs, _ = env.reset(seed=0)
    for _ in range(50):
        normalized = np.clip((obs - policy.obs_mean) / policy.obs_std, -10, 10)
        expected, _ = model.predict(normalized.astype(np.float32), deterministic=True)
        action = policy.act(obs)
        np.testing.assert_allclose(action, np.clip(expected, -1, 1), atol=1e-5)
        obs, *_ = env.step(action.astype(np.float32))


def test_heli_train_refuses_bad_input_with_the_reason(tmp_path):
    heli = str(executable('heli_tools', 'heli'))
    (tmp_path / 'file').write_text('x')
    for argv, says in ((['--steps', '0'], '--steps'), (['--steps', '10', '--algo', 'dqn'], 'dqn'),
                       (['--steps', '10', '--env', 'CartPole-v1'], 'unknown environment'),
                       (['--steps', '10', '--envs', '5000'], '--envs')):
        run = subprocess.run([heli, 'train', '--out', str(tmp_path / 'out'), *argv],
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 2 and says in run.stderr, run.stderr
        assert 'Traceback' not in run.stderr
    run = subprocess.run([heli, 'train', '--out', str(tmp_path / 'file'), '--steps', '10'],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and 'is a file' in run.stderr and 'x' not in run.stdout


def test_heli_evaluate_flies_a_policy_file():
    heli = str(executable('heli_tools', 'heli'))
    run = subprocess.run([heli, 'evaluate', installed_policy(), '--episodes', '1', '--json'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    figures = json.loads(run.stdout)
    direct = evaluate(policy_of(installed_policy()), 'heli_gym/Hover-v0', 1)
    assert figures['mean_return'] == pytest.approx(direct['mean_return'], rel=1e-12)
    assert figures['crashes'] == 0
    with pytest.raises(ValueError, match='acts at 50 Hz, the env at 100 Hz'):
        evaluate(policy_of(installed_policy()), 'heli_gym/Hover-v0', 1, control_rate=100.0)
