"""Benchmarks of the learning environments (heli_gym): env steps a second of one env
through Gymnasium's API and of the batched env at N = 1, 64 and 1024, one process (one
core), moderate turbulence and servos on, zero actions (the trim); and in the same run
the peer, RotorPy's batched quadrotors at the same N (:mod:`.rotorpy`), when installed."""
from __future__ import annotations

import statistics
import time

import numpy as np

#: Wall time [s] each figure is timed for, and its repeats (the median is reported).
SECONDS, REPEATS = 2.0, 3
#: The batch sizes timed.
SIZES = (1, 64, 1024)
OPTIONS = {'turbulence': 'moderate', 'servos': True}


def _single_rate() -> float:
    import gymnasium as gym

    import heli_gym  # noqa: F401
    env = gym.make('heli_gym/Hover-v0', **OPTIONS)
    env.reset(seed=0)
    action = np.zeros(4, dtype=np.float32)
    samples = []
    for _ in range(REPEATS):
        steps, start = 0, time.perf_counter()
        while time.perf_counter() - start < SECONDS:
            _, _, terminated, truncated, _ = env.step(action)
            steps += 1
            if terminated or truncated:
                env.reset()
        samples.append(steps / (time.perf_counter() - start))
    return statistics.median(samples)


def batch_rate(step, n: int, seconds: float = SECONDS, repeats: int = REPEATS) -> float:
    """Median env steps a second of ``step(actions)`` on a batch of ``n`` (zero actions)
    over ``repeats`` runs of ``seconds`` [s] each, after one step outside the timing (a
    compile or a cache load)."""
    actions = np.zeros((n, 4), dtype=np.float32)
    step(actions)
    samples = []
    for _ in range(repeats):
        steps, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            step(actions)
            steps += n
        samples.append(steps / (time.perf_counter() - start))
    return statistics.median(samples)


def _vector_rate(n: int) -> float:
    import gymnasium as gym

    import heli_gym  # noqa: F401
    vec = gym.make_vec('heli_gym/Hover-v0', num_envs=n, vectorization_mode='vector_entry_point',
                       **OPTIONS)
    vec.reset(seed=0)
    return batch_rate(vec.step, n)


def run() -> dict:
    """``gym_steps_per_s`` (one env through ``gymnasium.make``'s wrappers) and
    ``gym_vec_steps_per_s`` (N = 1024), with ``gym_vec_steps_per_s_by_n`` for every N of
    :data:`SIZES`; with RotorPy installed, ``rotorpy_vec_steps_per_s_by_n`` and
    ``gym_vs_rotorpy_ratio`` (N = 1024; ``gym_vs_rotorpy_ratio_by_n`` at each N), each
    size of the two timed one after the other (the machine's load alike), else None."""
    from . import rotorpy
    by_n, peer = {}, {}
    for n in SIZES:
        by_n[n] = _vector_rate(n)
        if rotorpy.available():
            peer[n] = rotorpy.vector_rate(n, batch_rate)
    figures = {'gym_steps_per_s': _single_rate(), 'gym_vec_steps_per_s': by_n[1024],
               'gym_vec_steps_per_s_by_n': by_n, 'gym_vs_rotorpy_ratio': None}
    if peer:
        ratios = {n: by_n[n] / peer[n] for n in SIZES}
        figures.update(rotorpy_vec_steps_per_s_by_n=peer, gym_vs_rotorpy_ratio=ratios[1024],
                       gym_vs_rotorpy_ratio_by_n=ratios)
    else:
        figures['gym_note'] = 'RotorPy (the peer) is not installed: ./scripts/bench installs it'
    return figures
