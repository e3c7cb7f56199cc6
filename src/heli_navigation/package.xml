<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_navigation</name>
  <version>0.1.0</version>
  <description>The X-Cell 60 suite's navigation filter, ROS-free: an error-state extended Kalman filter over position, velocity, attitude and the IMU's biases, predicting with the IMU and correcting with GNSS position and velocity (with their latency), the barometer's height and the magnetometer's heading, behind innovation gates; and the estimator node, which runs it on the sim's sensor topics and publishes odom/estimate and /diagnostics.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>heli_dynamics</exec_depend>
  <exec_depend>heli_msgs_py</exec_depend>
  <exec_depend>heli_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pymap3d</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
