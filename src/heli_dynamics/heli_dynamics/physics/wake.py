"""Main-rotor wake at the tail: the wake factor K_lambda, paper eqs. (17)-(18)."""

from ..jit import hot


@hot
def tail_vertical_velocity(p, wa: float, q_rate: float, mr_induced_velocity: float,
                           k_lambda: float) -> float:
    """Vertical air velocity at the tail rotor and fin, w + l_tr q - K_lambda V_i,MR [m/s] ([G15])."""
    return wa + p.l_tr * q_rate - k_lambda * mr_induced_velocity


@hot
def wake_factor(p, ua: float, wa: float, induced_velocity: float) -> float:
    """Fraction K_lambda of the MR induced velocity felt at the tail [-], 0 ... K_lambda_max.

    Eq. (17) interpolated between the wake's first touch (g_i) and full immersion
    (g_f) of the tail, and zero when the wake does not go down (V_i <= w_a), as [G15].
    """
    down = induced_velocity - wa
    if down <= 0.0:
        return 0.0
    ratio = ua / down
    if ratio <= p.g_i:
        return 0.0
    if ratio >= p.g_f:
        return p.K_lambda_max
    return p.K_lambda_max * (ratio - p.g_i) / (p.g_f - p.g_i)
