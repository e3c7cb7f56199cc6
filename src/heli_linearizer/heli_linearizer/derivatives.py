"""Component stability derivatives at a trim: the paper's Tables 2-9 for any condition.

Flapping (Tables 2-3) is the quasi-static flapping response, a1s = -(d a1s_dot / dx) /
(d a1s_dot / d a1s), so d a1s / d q = -tau_e. Rotor thrust, torque and induced
velocity (Tables 4-9) are differentiated with the same Richardson-checked central
differences as A and B. SI units, angles and inputs in rad.
"""
from __future__ import annotations

import numpy as np

from heli_dynamics import labels

from .linearize import jacobian, steps_for

#: Rotor quantities of Tables 4-9 and their units.
QUANTITY_UNITS = {'a1s': 'rad', 'b1s': 'rad', 'T_MR': 'N', 'Q_MR': 'N m', 'w_i_MR': 'm/s',
                  'T_TR': 'N', 'Q_TR': 'N m', 'v_i_TR': 'm/s'}
#: Variables the derivatives are taken with respect to: body velocities, rates, inputs.
VARIABLES = ('u', 'v', 'w', 'p', 'q', 'r') + labels.INPUTS
_VARIABLE_UNITS = ('m/s',) * 3 + ('rad/s',) * 3 + labels.INPUT_UNITS


def derivative_unit(quantity: str, variable: str) -> str:
    """Unit of d(quantity)/d(variable)."""
    top = QUANTITY_UNITS[quantity]
    bottom = _VARIABLE_UNITS[VARIABLES.index(variable)]
    return f'{top} / ({bottom})'


def _rotor_quantities(model, x, u) -> np.ndarray:
    loads = model.loads_at(x, u)
    mr, tr = loads.main_rotor, loads.tail_rotor
    return np.array([mr.thrust, mr.torque, mr.induced_velocity,
                     tr.thrust, tr.torque, tr.induced_velocity])


def component_derivatives(model, trim, lin) -> dict:
    """{(quantity, variable): value} at ``trim``; ``lin`` is the linear model at that trim."""
    x_full = np.array(trim.state, dtype=float)
    u0 = np.array(trim.inputs, dtype=float)
    z0 = np.concatenate([x_full[:6], u0])

    def quantities(z):
        x = x_full.copy()
        x[:6] = z[:6]
        return _rotor_quantities(model, x, z[6:])

    rotor, _ = jacobian(quantities, z0, steps_for(z0, _VARIABLE_UNITS))
    out = {}
    for i, name in enumerate(('T_MR', 'Q_MR', 'w_i_MR', 'T_TR', 'Q_TR', 'v_i_TR')):
        for j, var in enumerate(VARIABLES):
            out[(name, var)] = float(rotor[i, j])
    for flap in ('a1s', 'b1s'):
        row = lin.state_names.index(flap)
        diagonal = lin.a[row, row]
        for var in VARIABLES:
            if var in lin.state_names:
                value = lin.a[row, lin.state_names.index(var)]
            else:
                value = lin.b[row, lin.input_names.index(var)]
            out[(flap, var)] = float(-value / diagonal)
    return out
