cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

# The standard tf2_msgs/msg/TFMessage (ROS 2 Jazzy), built here because no wheel ships it: /tf and
# /tf_static carry it under its standard package and type name, so that every tool recognises them.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
