# A linear model dx/dt = A dx + B du about a trim (x_trim, u_trim).
# States and inputs are named as in the paper, e.g. states
# u v w p q r phi theta psi a1s b1s and inputs delta_coll delta_ped delta_lat
# delta_long (eq. 47), in the body axes of the paper (FRD, NED earth axes).

std_msgs/Header header
FlightCondition condition  # the condition the trim was asked for

string form                # "full", "longitudinal", "lateral", "quasi_static", "with_servos",
                           # "longitudinal_quasi_static" or "lateral_quasi_static"

string[] state_names
string[] state_units       # SI, e.g. "m/s", "rad/s", "rad"
string[] input_names
string[] input_units       # "rad" for every stick input

uint32 n_states
uint32 n_inputs
float64[] a                # A, n_states x n_states, row-major [1/s or the ratio of units]
float64[] b                # B, n_states x n_inputs, row-major

float64[] x_trim           # trim state, n_states values, units as state_units
float64[] u_trim           # trim input, n_inputs values [rad]

# The response to the air: dx/dt = A dx + B du + E dd (added in the air issue; the fields
# above are unchanged). dd is the air's velocity u_g v_g w_g [m/s] in the paper's body
# axes (FRD) and the turbulence's rotational components p_g q_g r_g [rad/s].
string[] disturbance_names
string[] disturbance_units
uint32 n_disturbances
float64[] e                # E, n_states x n_disturbances, row-major
