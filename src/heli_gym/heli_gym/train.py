"""Train a policy on an environment with stable-baselines3 (the training extra,
requirements-train.txt) and export it as a policy file that numpy flies
(:mod:`heli_control.mlp`).

``train`` writes to its folder: ``policy.npz`` (the exported mean action and the
observation normalization), ``model.zip`` (SB3's own, to resume or inspect),
``progress.csv`` (SB3's log, one row per rollout), ``learning_curve.png`` and
``train.json`` (the command's options, the seed, the wall time, the versions).
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from heli_control import mlp

from . import env as _env  # noqa: F401  (the ids are registered by the package)
from .fleet import hover_trim

ALGOS = ('ppo',)
#: Bounds of one training request.
MAX_STEPS = 100_000_000
MAX_ENVS = 1024
#: SB3's VecNormalize clip of the normalized observation and its epsilon.
OBS_CLIP = 10.0
OBS_EPSILON = 1e-8


def ppo_settings(num_envs: int) -> dict:
    """PPO's settings for these environments: rollouts of 256 control steps (5.1 s at
    50 Hz) per vehicle, minibatches of 1024, gamma 0.995 (a horizon of about 4 s at
    50 Hz), a small first exploration (std 0.22 of the stick range: a wider one crashes
    the hover in a few steps and teaches nothing), tanh MLPs of 64 x 64."""
    import torch
    return dict(n_steps=256, batch_size=min(1024, 256 * num_envs), n_epochs=10,
                gamma=0.995, gae_lambda=0.95, learning_rate=3e-4, clip_range=0.2,
                ent_coef=0.0, max_grad_norm=0.5,
                policy_kwargs=dict(net_arch=dict(pi=[64, 64], vf=[64, 64]),
                                   activation_fn=torch.nn.Tanh, log_std_init=-2.5))


class _Progress:
    """A tqdm bar of the steps trained (an SB3 callback's body)."""

    def __init__(self, total: int, enabled: bool):
        from tqdm import tqdm
        self.bar = tqdm(total=total, unit='step', disable=not enabled, smoothing=0.05)

    def update(self, steps: int) -> None:
        self.bar.update(steps - self.bar.n)


def _callback(total: int, progress: bool):
    from stable_baselines3.common.callbacks import BaseCallback

    class Progress(BaseCallback):
        def _on_training_start(self) -> None:
            self.bar = _Progress(total, progress)

        def _on_step(self) -> bool:
            self.bar.update(self.num_timesteps)
            return True

        def _on_training_end(self) -> None:
            self.bar.bar.close()

    return Progress()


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
             provenance)


def plot_curve(progress_csv: Path, out: Path, title: str) -> None:
    """The mean episode return and length against the steps trained, from SB3's log."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    import pandas as pd
    log = pd.read_csv(progress_csv)
    fig, (ret, length) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    steps = log['time/total_timesteps'] / 1e6
    ret.plot(steps, log['rollout/ep_rew_mean'])
    ret.set_ylabel('mean episode return')
    ret.set_yscale('symlog')
    ret.set_title(title)
    length.plot(steps, log['rollout/ep_len_mean'])
    length.set_ylabel('mean episode length [steps]')
    length.set_xlabel('control steps trained [millions]')
    for axes in (ret, length):
        axes.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def train(env_id: str, algo: str, steps: int, out, seed: int = 0, num_envs: int = 16,
          progress: bool = True, command: str = '', **options) -> dict:
    """Train ``algo`` on ``num_envs`` batched vehicles of ``env_id`` (``options``: the
    env's) for ``steps`` control steps from ``seed``; write the folder ``out``. Returns
    the summary written to train.json."""
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from .sb3 import Sb3VecEnv
    if algo not in ALGOS:
        raise ValueError(f'algo must be one of {", ".join(ALGOS)}, got {algo!r:.40}')
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= MAX_STEPS:
        raise ValueError(f'steps must be an integer from 1 to {MAX_STEPS}, got {steps!r:.40}')
    if isinstance(num_envs, bool) or not isinstance(num_envs, int) or not 1 <= num_envs <= MAX_ENVS:
        raise ValueError(f'num_envs must be an integer from 1 to {MAX_ENVS}, got {num_envs!r:.40}')
    if env_id not in gym.registry or not env_id.startswith('heli_gym/'):
        raise ValueError(f'unknown environment {env_id!r:.60}')
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    batch = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode='vector_entry_point',
                         **options)
    config = batch.unwrapped.config   # type: ignore[attr-defined]  # a heli_gym batch
    settings = ppo_settings(num_envs)
    venv = VecNormalize(VecMonitor(Sb3VecEnv(batch.unwrapped)), norm_obs=True,  # type: ignore[arg-type]
                        norm_reward=True, clip_obs=OBS_CLIP, gamma=settings['gamma'],
                        epsilon=OBS_EPSILON)
    venv.seed(seed)
    model = PPO('MlpPolicy', venv, seed=seed, device='cpu', verbose=0, **settings)
    model.set_logger(configure(str(folder), ['csv']))
    start = time.monotonic()
    model.learn(total_timesteps=steps, callback=_callback(steps, progress))
    seconds = time.monotonic() - start
    model.save(folder / 'model.zip')
    provenance = (command or f'heli train --env {env_id} --algo {algo} --steps {steps} '
                  f'--seed {seed}') + f' (stable-baselines3 {stable_baselines3.__version__}, '
    provenance += f'torch {torch.__version__}, {model.num_timesteps} steps in {seconds:.0f} s)'
    export(model, venv, config, folder / 'policy.npz', provenance)
    if (folder / 'progress.csv').stat().st_size > 0:
        plot_curve(folder / 'progress.csv', folder / 'learning_curve.png', f'{algo} on {env_id}')
    summary = {'env': env_id, 'algo': algo, 'steps': int(model.num_timesteps), 'seed': seed,
               'num_envs': num_envs, 'options': options, 'wall_time_s': round(seconds, 1),
               'steps_per_s': round(model.num_timesteps / max(seconds, 1e-9), 1),
               'provenance': provenance,
               'files': sorted(p.name for p in folder.iterdir() if p.is_file())}
    (folder / 'train.json').write_text(json.dumps(summary, indent=2) + '\n')
    return summary


if __name__ == '__main__':      # python -m heli_gym.train STEPS OUT: a quick trial
    import sys
    print(json.dumps(train('heli_gym/Hover-v0', 'ppo', int(sys.argv[1]), sys.argv[2],
                           progress=os.isatty(2)), indent=2))
