"""Main rotor: thrust, inflow and torque (paper eqs. 12-16) and its hub forces and moments."""
from __future__ import annotations

import math
from typing import NamedTuple

from ..jit import hot
from .ground_effect import ground_coefficient
from .rotor import solve_inflow, torque_coefficient


class RotorState(NamedTuple):
    """What a rotor produces at one instant (SI units)."""

    thrust: float        # T [N], along the rotor's thrust direction
    c_t: float           # thrust coefficient [-]
    torque: float        # aerodynamic torque Q [N m]
    c_q: float           # torque coefficient [-]
    inflow: float        # lambda0, induced velocity / tip speed [-]
    induced_velocity: float  # lambda0 * Omega R [m/s]
    mu: float            # in-plane advance ratio [-]
    mu_z: float          # axial advance ratio, along the induced flow [-]
    theta0: float        # collective blade pitch [rad]
    iterations: int      # inflow iterations used
    limited: bool        # C_T clipped to its maximum
    vortex_ring: bool    # inside the vortex ring boundary (Johnson's model)


@hot
def rotor_state(theta0: float, mu: float, mu_z: float, tip_speed: float, radius: float,
                a: float, sigma: float, cd0: float, eta_w: float, ct_max: float,
                rho: float, ground: float, johnson: bool, thrust_factor: float,
                guess: float) -> RotorState:
    """Thrust and torque of a two-bladed untwisted rotor, eqs. (12)-(16), in air of
    density ``rho`` [kg/m^3], with the ground-effect coefficient ``ground``, Johnson's
    vortex-ring inflow (``johnson``) and the inflow's warm start ``guess`` (NaN: none) of
    :func:`.rotor.solve_inflow`.

    ``thrust_factor`` scales the thrust (not the torque): the tail rotor's fin
    blockage f_t of eq. (17).
    """
    lam, ct, iterations, limited, vrs = solve_inflow(theta0, mu, mu_z, a * sigma, eta_w,
                                                     ct_max, ground, johnson, guess)
    cq = torque_coefficient(ct, lam, mu, mu_z, sigma, cd0)
    pressure_area = rho * tip_speed * tip_speed * math.pi * radius * radius
    return RotorState(thrust_factor * ct * pressure_area, ct, cq * pressure_area * radius, cq,
                      lam, lam * tip_speed, mu, mu_z, theta0, iterations, limited, vrs)


@hot
def main_rotor(p, rho: float, rotor_height: float, ua: float, va: float, wa: float,
               omega: float, coll: float, guess: float) -> RotorState:
    """Main-rotor state for body air velocities (ua, va, wa) [m/s], rotor speed [rad/s],
    air density [kg/m^3] and the hub's height above the ground [m] (inf: no ground);
    ``guess`` the inflow's warm start (NaN: none)."""
    tip_speed = omega * p.R_mr
    mu = math.sqrt(ua * ua + va * va) / tip_speed
    ground = ground_coefficient(p.R_mr, rotor_height) if p.cheeseman_bennett else 0.0
    return rotor_state(coll, mu, wa / tip_speed, tip_speed, p.R_mr, p.a_mr, p.sigma_mr,
                       p.CD0_mr, p.eta_w, p.CT_max_mr, rho, ground, p.johnson_inflow, 1.0,
                       guess)


@hot
def main_rotor_wrench(p, rotor: RotorState, a1s: float, b1s: float) -> tuple:
    """Body forces [N] and moments [N m] of the main rotor, paper eqs. (49)-(53).

    Thrust is normal to the tip-path plane; the hub spring K_beta and the thrust
    offset h_mr give the flapping moments. Yaw (torque reaction) is left to the
    drive-train, see :func:`heli_dynamics.engine.yaw_drive_torque`.
    """
    t = rotor.thrust
    x = -t * a1s
    y = t * b1s
    z = -t
    roll = p.K_beta * b1s + t * p.h_mr * math.sin(b1s)
    pitch = p.K_beta * a1s + t * p.h_mr * math.sin(a1s)
    return x, y, z, roll, pitch
