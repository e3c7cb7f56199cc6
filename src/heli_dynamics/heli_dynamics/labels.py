"""Names, units and indices of the model's states and inputs, as the paper writes them.

Body axes are the paper's: x forward, y right, z down (FRD); earth axes NED.
"""

#: The paper's 11 states (eq. 46 with flapping as augmented states, eq. 60).
STATES = ('u', 'v', 'w', 'p', 'q', 'r', 'phi', 'theta', 'psi', 'a1s', 'b1s')
STATE_UNITS = ('m/s', 'm/s', 'm/s', 'rad/s', 'rad/s', 'rad/s', 'rad', 'rad', 'rad', 'rad', 'rad')
#: Position in the NED earth frame, appended after the paper's states.
POSITION = ('x_n', 'y_e', 'z_d')
#: Rotor-speed states, appended when the governor is on.
GOVERNOR_STATES = ('Omega', 'omega_i')
GOVERNOR_UNITS = ('rad/s', 'rad')

#: Inputs in the order of eq. (47).
INPUTS = ('delta_coll', 'delta_ped', 'delta_lat', 'delta_long')
INPUT_UNITS = ('rad', 'rad', 'rad', 'rad')

U, V, W, P, Q, R, PHI, THETA, PSI, A1S, B1S = range(11)
X_N, Y_E, Z_D = 11, 12, 13
OMEGA, OMEGA_I = 14, 15
COLL, PED, LAT, LONG = range(4)

#: The longitudinal-vertical and lateral-directional subsets of eq. (60).
LONGITUDINAL = ('u', 'w', 'q', 'theta', 'a1s')
LATERAL = ('v', 'p', 'r', 'phi', 'b1s')


def state_names(governor: bool = False) -> tuple:
    """Names of the full simulation state: paper states, position, rotor speed if governed."""
    return STATES + POSITION + (GOVERNOR_STATES if governor else ())


def state_units(governor: bool = False) -> tuple:
    """Units of :func:`state_names`, in the same order."""
    return STATE_UNITS + ('m', 'm', 'm') + (GOVERNOR_UNITS if governor else ())
