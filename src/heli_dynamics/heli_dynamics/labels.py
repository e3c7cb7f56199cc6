"""Names, units and indices of the model's states and inputs, as the paper writes them.

Body axes are the paper's: x forward, y right, z down (FRD); earth axes NED. Two state
layouts share the first six states (body velocities and rates):

* Euler layout, for trim and linearization: ``u v w p q r phi theta psi a1s b1s``, then
  ``x_n y_e z_d`` (and ``Omega omega_i`` with the governor);
* quaternion layout, for simulation: ``u v w p q r qw qx qy qz a1s b1s x_n y_e z_d``
  (and ``Omega omega_i``), the attitude a unit quaternion (scalar first) body -> NED.

This module is the one definition of both; everything else indexes through it.
"""

#: The paper's 11 states (eq. 46 with flapping as augmented states, eq. 60).
STATES = ('u', 'v', 'w', 'p', 'q', 'r', 'phi', 'theta', 'psi', 'a1s', 'b1s')
STATE_UNITS = ('m/s', 'm/s', 'm/s', 'rad/s', 'rad/s', 'rad/s', 'rad', 'rad', 'rad', 'rad', 'rad')
#: Position in the NED earth frame, appended after the paper's states.
POSITION = ('x_n', 'y_e', 'z_d')
#: Rotor-speed states, appended when the governor is on.
GOVERNOR_STATES = ('Omega', 'omega_i')
GOVERNOR_UNITS = ('rad/s', 'rad')
#: The states an odometry message gives (velocities, rates, attitude), paper names.
MEASURED = STATES[:9]

#: Inputs in the order of eq. (47).
INPUTS = ('delta_coll', 'delta_ped', 'delta_lat', 'delta_long')
INPUT_UNITS = ('rad', 'rad', 'rad', 'rad')

# Euler layout
U, V, W, P, Q, R, PHI, THETA, PSI, A1S, B1S = range(11)
X_N, Y_E, Z_D = 11, 12, 13
OMEGA, OMEGA_I = 14, 15
COLL, PED, LAT, LONG = range(4)

# quaternion layout
#: Names of the quaternion-layout states, without the governor's.
QUATERNION_STATES = STATES[:6] + ('qw', 'qx', 'qy', 'qz') + ('a1s', 'b1s') + POSITION
#: Index of qw (qx, qy, qz follow), of a1s (b1s follows), of x_n (y_e, z_d follow) and,
#: with the governor, of Omega (omega_i follows).
QUAT_W, QUAT_A1S, QUAT_X_N, QUAT_OMEGA = 6, 10, 12, 15
#: The parts of a quaternion-layout state (VELOCITY, RATES and BODY are those of both).
VELOCITY = slice(U, W + 1)
RATES = slice(P, R + 1)
BODY = slice(U, R + 1)
ATTITUDE = slice(QUAT_W, QUAT_W + 4)
FLAPPING = slice(QUAT_A1S, QUAT_A1S + 2)
POSITION_NED = slice(QUAT_X_N, QUAT_X_N + 3)

#: The longitudinal-vertical and lateral-directional subsets of eq. (60).
LONGITUDINAL = ('u', 'w', 'q', 'theta', 'a1s')
LATERAL = ('v', 'p', 'r', 'phi', 'b1s')


def state_names(governor: bool = False) -> tuple:
    """Names of the full Euler-layout state: paper states, position, rotor speed if governed."""
    return STATES + POSITION + (GOVERNOR_STATES if governor else ())


def state_units(governor: bool = False) -> tuple:
    """Units of :func:`state_names`, in the same order."""
    return STATE_UNITS + ('m', 'm', 'm') + (GOVERNOR_UNITS if governor else ())


def quaternion_state_names(governor: bool = False) -> tuple:
    """Names of the full quaternion-layout state."""
    return QUATERNION_STATES + (GOVERNOR_STATES if governor else ())
