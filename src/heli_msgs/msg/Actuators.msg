# The X-Cell 60's servos: the stick commands they were given and the positions the
# swashplate and tail reached, which the model flies. Inputs in the order of eq. (47).

std_msgs/Header header

string[] names           # delta_coll delta_ped delta_lat delta_long
float64[] command        # the commands received on cmd_sticks/joy (after clamping) [rad]
float64[] position       # the achieved positions [rad]: equal to command when
                         # servo_dynamics is false
bool servo_dynamics      # true: the servo transfer functions, delay and slew limit apply
