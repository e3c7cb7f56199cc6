"""Engine, governor and drive train of the MIT model ([G15] 15.4.2), behind a switch."""
from __future__ import annotations

from ..jit import hot


@hot
def throttle(p, omega: float, omega_i: float) -> float:
    """Governor throttle delta_t in [0, 1]: PI on the rotor-speed error."""
    delta_t = p.K_p * (p.Omega_nom - omega) + p.K_i * omega_i
    return min(1.0, max(0.0, delta_t))


@hot
def engine_torque(p, omega: float, omega_i: float) -> float:
    """Engine torque at the main-rotor shaft, Q_e = P_e / Omega [N m]."""
    power = p.P_idle + (p.P_max - p.P_idle) * throttle(p, omega, omega_i)
    return power / omega


@hot
def governor_rates(p, omega: float, omega_i: float, q_mr: float, q_tr: float,
                   r_dot: float) -> tuple[float, float]:
    """d(Omega)/dt [rad/s^2] and d(omega_i)/dt [rad/s]; integrator held while saturated."""
    omega_dot = r_dot + (engine_torque(p, omega, omega_i) - q_mr - p.n_tr * q_tr) / p.I_rot
    error = p.Omega_nom - omega
    delta_t = p.K_p * error + p.K_i * omega_i
    windup = (delta_t >= 1.0 and error > 0.0) or (delta_t <= 0.0 and error < 0.0)
    return omega_dot, 0.0 if windup else error


@hot
def yaw_drive_torque(p, omega: float, omega_i: float, q_mr: float, q_tr: float) -> float:
    """Yawing moment of the drive train on the fuselage [N m] (rotor turns clockwise from above).

    Without governor (the paper): the MR torque reaction -Q_MR, plus -n_tr Q_TR when
    option ``tail_rotor_torque_axis`` is ``yaw`` ([G15], G6). With governor: the
    engine reaction -Q_e, less the TR share when that acts about the pitch axis.
    """
    tr_in_yaw = not p.tail_rotor_torque_in_pitch
    if not p.governor:
        return -q_mr - (p.n_tr * q_tr if tr_in_yaw else 0.0)
    return -engine_torque(p, omega, omega_i) + (0.0 if tr_in_yaw else p.n_tr * q_tr)
