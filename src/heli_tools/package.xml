<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_tools</name>
  <version>0.1.0</version>
  <description>Desk tools of the X-Cell 60 suite: the heli command-line tool, the paper and linear-model reports, plots, benchmarks (against JSBSim when installed) and offline validation of the linear models against recorded flights.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>heli_ros</exec_depend>
  <exec_depend>heli_dynamics</exec_depend>
  <exec_depend>heli_navigation</exec_depend>
  <exec_depend>heli_linearizer</exec_depend>
  <exec_depend>heli_flight_test</exec_depend>
  <exec_depend>heli_flight_analysis</exec_depend>
  <exec_depend>heli_msgs</exec_depend>
  <exec_depend>heli_msgs_py</exec_depend>
  <exec_depend>domain_coordinator</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-allantools-pip</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>heli_control</exec_depend>
  <exec_depend>heli_gym</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-distributed-pip</exec_depend>
  <exec_depend>python3-pyarrow-pip</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-websockets</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
