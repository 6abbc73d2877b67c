# ROS 2 from pip wheels: the exported targets of the message packages named in FFLIGHT_MSG_DEPENDENCIES
# list include directories of the machine that built the wheels; drop the ones that do not exist here
# so the generators can use them (a no-op on a regular ROS 2 install). Included by msg_defs/CMakeLists.txt
# and msg_defs/tf2_msgs/CMakeLists.txt after their find_package calls.
foreach(_pkg ${FFLIGHT_MSG_DEPENDENCIES})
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
