# The true air at the simulated vehicle, for recording and validation (ground truth).
# World vectors are in header.frame_id, the sim's odom frame: ENU (x east, y north, z up,
# REP 103/105). Body vectors are in child_frame_id, the vehicle's base_link: FLU (x forward,
# y left, z up). SI units.

std_msgs/Header header                  # stamp: sim time; frame_id: the world frame (ENU)
string child_frame_id                   # the body frame of the body vectors (FLU)

geometry_msgs/Vector3 wind              # [m/s] steady wind at the vehicle (where the air moves to), world
geometry_msgs/Vector3 turbulence        # [m/s] Dryden turbulence plus discrete gusts, world
geometry_msgs/Vector3 turbulence_rates  # [rad/s] rotational turbulence (Etkin's gust rates), body
geometry_msgs/Vector3 air_velocity      # [m/s] the vehicle's velocity through the air, body

float64 airspeed                        # [m/s] magnitude of air_velocity
float64 density                         # [kg/m^3] ISA at the vehicle's altitude
float64 static_pressure                 # [Pa]
float64 temperature                     # [K]
float64 height_above_ground             # [m] of the c.g. over the flat ground
bool vortex_ring_state                  # the main rotor is inside Johnson's vortex ring boundary
