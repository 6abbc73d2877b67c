cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

# tf2_msgs/msg/TFMessage for ROS 2 from pip wheels (scripts/setup.sh): as msg_defs/CMakeLists.txt,
# ROS 2 from pip wheels: the exported targets of std_msgs and builtin_interfaces list include
# directories of the machine that built the wheels; drop the ones that do not exist here so
# the generators can use them (a no-op on a regular ROS 2 install).
foreach(_pkg geometry_msgs std_msgs builtin_interfaces)
  foreach(_gen rosidl_generator_c rosidl_generator_py rosidl_typesupport_c rosidl_typesupport_cpp
          rosidl_typesupport_introspection_c rosidl_typesupport_introspection_cpp
          rosidl_typesupport_fastrtps_c rosidl_typesupport_fastrtps_cpp rosidl_generator_cpp)
    set(_target ${_pkg}::${_pkg}__${_gen})
    if(TARGET ${_target})
      get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
      if(_dirs)
        set(_kept "")
        foreach(_dir ${_dirs})
          if(EXISTS "${_dir}" OR _dir MATCHES "^\\$<")
            list(APPEND _kept "${_dir}")
          endif()
        endforeach()
        set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
      endif()
    endif()
  endforeach()
endforeach()

file(GLOB _msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${_msg_files} DEPENDENCIES geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
