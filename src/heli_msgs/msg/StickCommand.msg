# Stick command of the X-Cell 60: the paper's four control inputs (eq. 47), as
# absolute angles in radians (not deviations from trim). The simulator clips
# each one to its control limit and reports when it does.
#
# Signs follow the paper's body axes (x forward, y right, z down):
#   collective   > 0 raises main-rotor blade pitch: more thrust, climb.
#   longitudinal > 0 tilts the tip-path plane aft (a1s > 0): nose up.
#   lateral      > 0 tilts the tip-path plane right (b1s > 0): roll right.
#   pedal        > 0 raises tail-rotor pitch: more tail thrust to the left,
#                  nose right (positive r in FRD, negative yaw rate in FLU).

std_msgs/Header header   # stamp: sim time the command is meant for

float64 collective       # delta_coll [rad], main-rotor collective pitch
float64 longitudinal     # delta_long [rad], longitudinal cyclic
float64 lateral          # delta_lat  [rad], lateral cyclic
float64 pedal            # delta_ped  [rad], tail-rotor collective pitch
