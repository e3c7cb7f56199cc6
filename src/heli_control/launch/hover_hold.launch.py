"""ros2 launch heli_control hover_hold.launch.py [params_file:=...] [namespace:=...]
[initial_condition:=hover] [open_loop:=false] [vehicles:=1]: the suite with the hover_hold
controller and its pattern."""
from heli_ros.launch_description import generate


def generate_launch_description():
    return generate(controller=True)
