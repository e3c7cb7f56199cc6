"""First-order tip-path-plane flapping with the stabilizer bar, paper eqs. (19)-(20)."""
from __future__ import annotations

from ..jit import hot


@hot
def flapping_time_constant(p, omega: float) -> float:
    """Effective rotor time constant tau_e [s]: constant, or 16/(gamma_fb Omega) of [G15] (G2)."""
    if p.lock_number_tau_e:
        return 16.0 / (p.gamma_fb * omega)
    return p.tau_e


@hot
def flapping_rates(p, a1s: float, b1s: float, p_rate: float, q_rate: float,
                   ua: float, va: float, wa: float, omega: float, mu: float, inflow: float,
                   coll: float, lat: float, lon: float) -> tuple[float, float]:
    """Rates of longitudinal and lateral flapping, d(a1s)/dt and d(b1s)/dt [rad/s].

    ``mu`` and ``inflow`` are the main rotor's advance and inflow ratios (RotorState).

    The speed derivatives are those of [G15]: da1/dmu = 2 K_mu (4 delta_coll/3 - lambda0),
    da1/dmu_z = K_mu 16 mu^2 / ((1 - mu^2/2)(8|mu| + a sigma)) sign(u). The lateral
    speed term's sign is option ``lateral_flapping_sign`` (G3): ``physical`` flaps the
    disk away from the incoming air, ``as_printed`` follows eq. (20) with [G15]'s
    db1/dmu_v = -da1/dmu.
    """
    tip_speed = omega * p.R_mr
    tau = flapping_time_constant(p, omega)
    gain = (omega / p.Omega_nom) ** 2
    da1_dmu = 2.0 * p.K_mu * (4.0 * coll / 3.0 - inflow)
    da1_dmuz = (p.K_mu * 16.0 * mu * mu
                / ((1.0 - 0.5 * mu * mu) * (8.0 * mu + p.a_mr * p.sigma_mr)))
    if ua < 0.0:
        da1_dmuz = -da1_dmuz
    lateral_sign = -1.0 if p.physical_lateral_flapping else 1.0
    a1s_dot = (-q_rate - a1s / tau
               + (da1_dmu * ua + da1_dmuz * wa) / (tip_speed * tau)
               + gain * p.A_dlon * lon / tau)
    b1s_dot = (-p_rate - b1s / tau
               + lateral_sign * da1_dmu * va / (tip_speed * tau)
               + gain * p.B_dlat * lat / tau)
    return a1s_dot, b1s_dot
