"""``sim`` executable. The simulator node (Odometry, Imu, /clock) comes with the ROS-suite issue."""
import sys


def main(args=None):
    """Say plainly that the node is not built yet, and exit non-zero."""
    print('heli_dynamics sim: not available yet; the simulator node comes with the ROS-suite '
          'issue. The model runs today: `heli trim`, `heli bench`.', file=sys.stderr)
    return 2
