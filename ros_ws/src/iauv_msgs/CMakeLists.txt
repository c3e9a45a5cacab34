cmake_minimum_required(VERSION 3.8)
project(iauv_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

set(msg_files
  "msg/Contact.msg"
  "msg/ContactArray.msg"
  "msg/GraspContact.msg"
  "msg/GraspPlan.msg"
  "msg/MissionPhase.msg"
  "msg/PoseEstimateStatus.msg"
  "msg/FingerState.msg"
  "msg/GripperState.msg"
  "msg/ArmState.msg"
  "msg/Readiness.msg"
  "msg/SimulatorInfo.msg"
  "msg/ThrusterCommand.msg"
)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msg_files}
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
