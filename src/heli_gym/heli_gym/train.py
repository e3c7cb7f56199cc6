"""Train a policy on an environment with stable-baselines3 (the training extra,
requirements-train.txt) and export it as a policy file that numpy flies
(:mod:`heli_control.mlp`).

``train`` writes to its folder: ``policy.npz`` (the exported mean action and the
observation normalization of the best evaluation), ``model.zip`` (SB3's own at the end,
to resume or inspect), ``progress.csv`` (SB3's log, one row per rollout),
``evaluations.csv`` (each evaluation's steps, mean return and crashes),
``learning_curve.png`` and ``train.json`` (the command's options, the seed, the wall
time, the versions, the best evaluation).
"""
from __future__ import annotations

import csv
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from heli_control import mlp
from heli_control.mlp import MlpPolicy

from . import checked_id
from .fleet import hover_trim
from .vector import HeliVectorEnv

ALGOS = ('ppo',)
#: Bounds of one training request.
MAX_STEPS = 100_000_000
MAX_ENVS = 1024
#: SB3's VecNormalize clip of the normalized observation and its epsilon.
OBS_CLIP = 10.0
OBS_EPSILON = 1e-8
#: The evaluation: every EVAL_EVERY control steps trained, the exported policy flies
#: EVAL_EPISODES episodes of fixed seeds (EVAL_SEED on, none of training's streams).
EVAL_EVERY = 250_000
EVAL_EPISODES = 8
EVAL_SEED = 1_000_000


def ppo_settings(num_envs: int) -> dict:
    """PPO's settings for these environments: rollouts of 256 control steps (5.1 s at
    50 Hz) per vehicle, minibatches of 1024, gamma 0.995 (a horizon of about 4 s at
    50 Hz), a learning rate of 3e-4, a small first exploration
    (std 0.08 of the stick range: at 0.22 the hover crashes in 4 s, before anything is
    learned), tanh MLPs of 64 x 64."""
    import torch
    return dict(n_steps=256, batch_size=min(1024, 256 * num_envs), n_epochs=10,
                gamma=0.995, gae_lambda=0.95, learning_rate=3e-4,
                clip_range=0.2, ent_coef=0.0, max_grad_norm=0.5,
                policy_kwargs=dict(net_arch=dict(pi=[64, 64], vf=[64, 64]),
                                   activation_fn=torch.nn.Tanh, log_std_init=-2.5))


def export(model, normalize, config, path: Path, provenance: str) -> None:
    """Write ``model``'s mean action with ``normalize``'s observation statistics as a
    policy file (:mod:`heli_control.mlp`)."""
    import torch
    policy = model.policy
    linear = [m for m in policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    linear.append(policy.action_net)
    layers = [(m.weight.detach().cpu().numpy(), m.bias.detach().cpu().numpy()) for m in linear]
    activation = {torch.nn.Tanh: 'tanh', torch.nn.ReLU: 'relu'}[policy.activation_fn]
    trim = hover_trim(config)
    rms = normalize.obs_rms
    mlp.save(path, layers, activation, rms.mean, np.sqrt(rms.var + OBS_EPSILON), OBS_CLIP,
             trim.inputs, trim.model.input_limits, config.control_rate, config.altitude,
             provenance, config.observation)


def fly_batch(policy: MlpPolicy, batch: HeliVectorEnv, seed: int) -> tuple:
    """(mean return, crashes) of one episode of each vehicle of ``batch`` (autoreset
    off) from seeds ``seed`` on, flown by ``policy``."""
    batch.autoreset = False
    obs, _ = batch.reset(seed=seed)
    total = np.zeros(batch.num_envs)
    flying = np.ones(batch.num_envs, dtype=bool)
    crashed = np.zeros(batch.num_envs, dtype=bool)
    while flying.any():
        obs, rewards, terminated, truncated, _ = batch.step(policy.act(obs).astype(np.float32))
        total += np.where(flying, rewards, 0.0)
        crashed |= flying & terminated
        flying &= ~(terminated | truncated)
    return float(total.mean()), int(crashed.sum())


def _callback(total: int, progress: bool, evaluate):
    """SB3's callback: a tqdm bar of the steps trained, and ``evaluate(steps)`` every
    EVAL_EVERY steps and at the end."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm import tqdm

    class Progress(BaseCallback):
        def _on_training_start(self) -> None:
            self.bar = tqdm(total=total, unit='step', disable=not progress, smoothing=0.05)
            self.next = EVAL_EVERY

        def _on_step(self) -> bool:
            self.bar.update(self.num_timesteps - self.bar.n)
            if self.num_timesteps >= self.next:
                evaluate(self.num_timesteps)
                self.next += EVAL_EVERY
            return True

        def _on_training_end(self) -> None:
            self.bar.close()
            evaluate(self.num_timesteps)

    return Progress()


def _series(path: Path, x: str, *ys: str) -> list:
    """Columns ``x`` and ``ys`` of a CSV file as float arrays, over the rows that have
    them all."""
    with open(path, newline='') as f:
        rows = [r for r in csv.DictReader(f) if all(r.get(k) for k in (x, *ys))]
    return [np.array([float(r[k]) for r in rows]) for k in (x, *ys)]


def plot_curve(progress_csv: Path, evaluations_csv: Path, out: Path, title: str) -> None:
    """The mean episode return (of training's exploring policy, and of the evaluations'
    mean action) and the mean episode length against the steps trained (nothing before
    an episode has ended)."""
    steps, returns, lengths = _series(progress_csv, 'time/total_timesteps',
                                      'rollout/ep_rew_mean', 'rollout/ep_len_mean')
    eval_steps, eval_returns = _series(evaluations_csv, 'steps', 'mean_return')
    if not len(steps):
        return
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (ret, length) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ret.plot(steps / 1e6, returns, label='training')
    ret.plot(eval_steps / 1e6, eval_returns, 'o-',
             label=f'evaluation ({EVAL_EPISODES} fixed seeds, mean action)')
    ret.set_ylabel('mean episode return')
    ret.set_yscale('symlog')
    ret.legend()
    ret.set_title(title)
    length.plot(steps / 1e6, lengths)
    length.set_ylabel('mean episode length\n[steps, training]')
    length.set_xlabel('control steps trained [millions]')
    for axes in (ret, length):
        axes.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _checked(env_id: str, algo: str, steps: int, num_envs: int) -> None:
    if algo not in ALGOS:
        raise ValueError(f'algo must be one of {", ".join(ALGOS)}, got {algo!r:.40}')
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= MAX_STEPS:
        raise ValueError(f'steps must be an integer from 1 to {MAX_STEPS}, got {steps!r:.40}')
    if isinstance(num_envs, bool) or not isinstance(num_envs, int) or not 1 <= num_envs <= MAX_ENVS:
        raise ValueError(f'num_envs must be an integer from 1 to {MAX_ENVS}, got {num_envs!r:.40}')
    checked_id(env_id)


def train(env_id: str, algo: str, steps: int, out, seed: int = 0, num_envs: int = 16,
          progress: bool = True, command: str = '', **options) -> dict:
    """Train ``algo`` on ``num_envs`` batched vehicles of ``env_id`` (``options``: the
    env's) for ``steps`` control steps from ``seed``; write the folder ``out``, its
    policy.npz the best of the evaluations. Returns the summary written to train.json."""
    _checked(env_id, algo, steps, num_envs)
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from .sb3 import Sb3VecEnv
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    batch = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode='vector_entry_point',
                         **options).unwrapped
    config = batch.config   # type: ignore[attr-defined]  # a heli_gym batch
    judge = HeliVectorEnv(EVAL_EPISODES, **{'task': config.task, **options})
    settings = ppo_settings(num_envs)
    venv = VecNormalize(VecMonitor(Sb3VecEnv(batch)), norm_obs=True,  # type: ignore[arg-type]
                        norm_reward=True, clip_obs=OBS_CLIP, gamma=settings['gamma'],
                        epsilon=OBS_EPSILON)
    venv.seed(seed)
    model = PPO('MlpPolicy', venv, seed=seed, device='cpu', verbose=0, **settings)
    model.set_logger(configure(str(folder), ['csv']))
    provenance = ((command or f'heli train --env {env_id} --algo {algo} --steps {steps} '
                   f'--seed {seed} --envs {num_envs}')
                  + f' (stable-baselines3 {stable_baselines3.__version__}, torch {torch.__version__})')
    start = time.monotonic()
    best: dict = {'mean_return': -np.inf}
    rows = []

    def evaluate(trained: int) -> None:
        candidate = folder / 'candidate.npz'
        text = f'{provenance}; evaluated after {trained} steps, {time.monotonic() - start:.0f} s'
        export(model, venv, config, candidate, text)
        mean_return, crashes = fly_batch(MlpPolicy(candidate), judge, EVAL_SEED)
        rows.append({'steps': trained, 'mean_return': mean_return, 'crashes': crashes})
        if mean_return > best['mean_return']:
            best.update(rows[-1])
            candidate.replace(folder / 'policy.npz')
        else:
            candidate.unlink()

    model.learn(total_timesteps=steps, callback=_callback(steps, progress, evaluate))
    seconds = time.monotonic() - start
    model.save(folder / 'model.zip')
    with open(folder / 'evaluations.csv', 'w', newline='') as f:
        writer = csv.DictWriter(f, ['steps', 'mean_return', 'crashes'])
        writer.writeheader()
        writer.writerows(rows)
    plot_curve(folder / 'progress.csv', folder / 'evaluations.csv',
               folder / 'learning_curve.png', f'{algo} on {env_id}')
    summary = {'env': env_id, 'algo': algo, 'steps': int(model.num_timesteps), 'seed': seed,
               'num_envs': num_envs, 'options': options, 'wall_time_s': round(seconds, 1),
               'steps_per_s': round(model.num_timesteps / max(seconds, 1e-9), 1),
               'provenance': provenance, 'best_evaluation': best,
               'files': sorted({p.name for p in folder.iterdir() if p.is_file()} | {'train.json'})}
    (folder / 'train.json').write_text(json.dumps(summary, indent=2) + '\n')
    return summary

