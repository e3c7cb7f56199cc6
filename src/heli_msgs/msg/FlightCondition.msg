# A flight condition to trim at. Axes as in the paper: body x forward,
# y right, z down (FRD); earth axes north-east-down (NED). SI units, radians.

uint8 HOVER = 0            # zero velocity over the ground, zero rates (nose into the wind)
uint8 BODY_VELOCITY = 1    # body velocities u, v, w relative to the air as in the paper's eq. (26)
uint8 AIRSPEED = 2         # airspeed, flight-path angle, sideslip and turn rate
uint8 GROUND_VELOCITY = 3  # velocity over the ground v_n, v_e, v_d and sideslip

uint8 kind                 # one of the constants above

# kind == BODY_VELOCITY
float64 u                  # [m/s] body x (forward) velocity relative to the air
float64 v                  # [m/s] body y (right) velocity
float64 w                  # [m/s] body z (down) velocity

# kind == AIRSPEED (sideslip also for GROUND_VELOCITY)
float64 airspeed           # [m/s] speed relative to the air, >= 0
float64 flight_path_angle  # [rad] gamma relative to the air, > 0 climbing, -pi/2 ... pi/2
float64 sideslip           # [rad] direction of flight through the air seen from the nose, in
                           # the horizontal plane: > 0 to the right, pi/2 sideways, pi rearward
float64 turn_rate          # [rad/s] heading rate psi_dot, > 0 turning right (clockwise seen from above)

# kind == GROUND_VELOCITY
float64 v_n                # [m/s] velocity over the ground, north
float64 v_e                # [m/s] east
float64 v_d                # [m/s] down

# every kind
float64 wind_n             # [m/s] steady wind (where the air moves to), north
float64 wind_e             # [m/s] east
float64 wind_d             # [m/s] down
float64 altitude           # [m] height of the c.g. above the ground; 0 = out of ground effect

# Parameter set: "paper", "gavrilets", or the path of a YAML parameter file.
# Empty means the default set.
string parameter_set
