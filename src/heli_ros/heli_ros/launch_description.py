"""The launch description both launch files build (``heli_dynamics sim.launch.py``: the
sim, linearizer and modal report; ``heli_control hover_hold.launch.py``: those and the
controller and pattern): the arguments, and one launch_ros Node per
:class:`heli_ros.suite.NodeSpec` of :func:`heli_ros.suite.plan`. ``launch`` and
``launch_ros`` are imported when a description is made: they exist on a full ROS 2
install, not on the machines this suite is developed on (no ``ros2 launch`` there)."""
from __future__ import annotations

from .suite import plan_from_launch

#: (name, default, description) of the launch arguments; params_file's default is the
#: installed config/sim.yaml of heli_dynamics.
ARGUMENTS = (
    ('params_file', None, 'parameter YAML of the nodes (default: heli_dynamics config/sim.yaml)'),
    ('namespace', '', 'namespace of the suite (the vehicles go under it)'),
    ('initial_condition', 'hover', 'the sim\'s initial condition: hover, body_velocity or airspeed'),
    ('open_loop', 'false', 'true: no controller and no pattern'),
    ('vehicles', '1', 'number of vehicles; more than one: namespaces heli1, heli2, ...'),
    ('view', 'false', 'true: also the live Foxglove view (heli view, ws://127.0.0.1:8765)'),
    ('estimate', 'false', 'true: the navigation filter publishes odom/estimate and the '
     'controller flies on it (heli_navigation estimator)'),
)


def generate(controller: bool):
    """A LaunchDescription of the suite; ``controller`` adds hover_hold and pattern."""
    from ament_index_python.packages import get_package_share_directory
    from launch.actions import DeclareLaunchArgument, OpaqueFunction
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node

    from launch import LaunchDescription

    default_params = f'{get_package_share_directory("heli_dynamics")}/config/sim.yaml'

    def nodes(context):
        value = {name: LaunchConfiguration(name).perform(context) for name, _, _ in ARGUMENTS}
        specs = plan_from_launch(value, controller)
        return [Node(package=spec.package, executable=spec.executable,
                     namespace=spec.namespace or '', parameters=[value['params_file'],
                                                                spec.parameters],
                     remappings=list(spec.remappings), output='screen') for spec in specs]

    arguments = [DeclareLaunchArgument(name, default_value=default_params if default is None
                                       else default, description=text)
                 for name, default, text in ARGUMENTS]
    return LaunchDescription([*arguments, OpaqueFunction(function=nodes)])
