# A flight condition to trim at. Axes as in the paper: body x forward,
# y right, z down (FRD); earth axes north-east-down (NED). SI units, radians.

uint8 HOVER = 0          # zero velocity, zero rates; other fields ignored
uint8 BODY_VELOCITY = 1  # body velocities u, v, w as in the paper's eq. (26); zero rates
uint8 AIRSPEED = 2       # airspeed, flight-path angle, sideslip and turn rate

uint8 kind               # one of the constants above

# kind == BODY_VELOCITY
float64 u                # [m/s] body x (forward) velocity relative to still air
float64 v                # [m/s] body y (right) velocity
float64 w                # [m/s] body z (down) velocity

# kind == AIRSPEED
float64 airspeed          # [m/s] speed relative to still air, >= 0
float64 flight_path_angle # [rad] gamma, > 0 climbing, < 0 descending
float64 sideslip          # [rad] beta = asin(v / airspeed), > 0 air from the right
float64 turn_rate         # [rad/s] heading rate psi_dot, > 0 turning right (clockwise seen from above)

# Parameter set: "paper", "gavrilets", or the path of a YAML parameter file.
# Empty means the default set.
string parameter_set
