"""ros2 launch heli_dynamics sim.launch.py [params_file:=...] [namespace:=...]
[initial_condition:=hover] [vehicles:=1]: the sim, the linearizer and the modal report."""
from heli_ros.launch_description import generate


def generate_launch_description():
    return generate(controller=False)
