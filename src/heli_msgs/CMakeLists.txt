cmake_minimum_required(VERSION 3.8)
project(heli_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/StickCommand.msg"
  "msg/FlightCondition.msg"
  "msg/LinearModel.msg"
  "msg/Mode.msg"
  "msg/ModalReport.msg"
  "msg/AirData.msg"
  "msg/Actuators.msg"
  "srv/Trim.srv"
  "srv/Linearize.srv"
  "srv/Reset.srv"
  "srv/Step.srv"
  "srv/Gust.srv"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
