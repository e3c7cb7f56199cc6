"""RotorPy's batched quadrotor environment as the peer of the learning environments
(benchmark only, optional: ``scripts/bench`` installs ``rotorpy`` with its batched
extra, requirements-bench.txt).

The figure is env steps a second of ``rotorpy.learning.quadrotor_environments``'s
``make_default_vec_env`` (its SB3 ``VecEnv`` of N Crazyflies in torch, CPU, one thread:
RK4 at its default 100 Hz, one integration step per env step, aerodynamic drag on, no
wind), commanding motor speeds, zero actions, as :mod:`.gym` times heli_gym.
"""
from __future__ import annotations


def available() -> bool:
    """True when rotorpy and torch (its batched extra) can be imported."""
    try:
        import rotorpy.learning.quadrotor_environments  # noqa: F401
    except ImportError:
        return False
    return True


def vector_rate(n: int, batch_rate) -> float:
    """Env steps a second of N batched quadrotors, timed by ``batch_rate(step, n)``
    (:func:`.gym.batch_rate`) on one torch thread."""
    import torch
    from rotorpy.learning.quadrotor_environments import make_default_vec_env
    from rotorpy.vehicles.crazyflie_params import quad_params
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        env = make_default_vec_env(n, quad_params, 'cmd_motor_speeds', torch.device('cpu'))
        env.reset()
        return batch_rate(env.step, n)
    finally:
        torch.set_num_threads(threads)
