cmake_minimum_required(VERSION 3.8)
project(fflight_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

set(FFLIGHT_MSG_DEPENDENCIES std_msgs builtin_interfaces)
include(${CMAKE_CURRENT_SOURCE_DIR}/pip_ros_targets.cmake)

file(GLOB _msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${_msg_files} DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
