<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_control</name>
  <version>0.1.0</version>
  <description>Example controller stack for the X-Cell 60 suite: an LQR position and speed hold designed at start-up from the linearizer service, gain-scheduled with airspeed, and a scripted setpoint pattern.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>heli_ros</exec_depend>
  <exec_depend>heli_dynamics</exec_depend>
  <exec_depend>heli_navigation</exec_depend>
  <exec_depend>heli_msgs</exec_depend>
  <exec_depend>heli_msgs_py</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pymap3d</exec_depend>
  <exec_depend>ament_index_python</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
