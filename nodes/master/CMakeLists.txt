ugv_component(ugv_master_node PORTABLE MACHINES
  SOURCES master_node.cpp gps_input.cpp inputs.cpp telemetry.cpp
  DEPENDS ugv_can ugv_dead_reckoning ugv_geo ugv_pose_history ugv_mapper ugv_ptem ugv_guidance
          ugv_controller ugv_pwm ugv_node_common ugv_runtime
  TESTS
    tests/nodes/master_node_test.cpp
    tests/nodes/gps_input_test.cpp
    tests/nodes/vehicle_params_test.cpp)

# The vehicle built into the images (nodes/master/default_vehicle.hpp): a name
# in vehicles/ or a path to a vehicle file. Its master parameters become a
# constexpr header at build time (cmake/vehicle_header.cmake), regenerated
# whenever the file changes.
set(UGV_VEHICLE "thesis-tank" CACHE STRING "the vehicle file built into the images (a name in vehicles/ or a path)")
if(EXISTS "${UGV_VEHICLE}" AND NOT IS_DIRECTORY "${UGV_VEHICLE}")
  get_filename_component(vehicle_file "${UGV_VEHICLE}" ABSOLUTE)
else()
  set(vehicle_file "${CMAKE_SOURCE_DIR}/vehicles/${UGV_VEHICLE}.json")
  if(NOT EXISTS "${vehicle_file}")
    message(FATAL_ERROR "UGV_VEHICLE=${UGV_VEHICLE}: no such vehicle file (nor ${vehicle_file})")
  endif()
endif()
get_filename_component(vehicle_name "${vehicle_file}" NAME_WE)
file(RELATIVE_PATH vehicle_source "${CMAKE_SOURCE_DIR}" "${vehicle_file}")
if(vehicle_source MATCHES "^\\.\\./")
  set(vehicle_source "${vehicle_file}")
endif()
set(vehicle_header_dir "${CMAKE_BINARY_DIR}/generated")
set(vehicle_header "${vehicle_header_dir}/nodes/master/default_vehicle_file.hpp")
set(vehicle_text "${vehicle_header_dir}/nodes/master/default_vehicle_text.hpp")
add_custom_command(
  OUTPUT "${vehicle_header}" "${vehicle_text}"
  COMMAND "${CMAKE_COMMAND}" "-DVEHICLE=${vehicle_file}" "-DNAME=${vehicle_name}" "-DSOURCE=${vehicle_source}"
          "-DOUT=${vehicle_header}" "-DOUT_TEXT=${vehicle_text}" -P "${CMAKE_SOURCE_DIR}/cmake/vehicle_header.cmake"
  DEPENDS "${vehicle_file}" "${CMAKE_SOURCE_DIR}/cmake/vehicle_header.cmake"
  COMMENT "vehicle header from ${vehicle_source}"
  VERBATIM)
add_custom_target(ugv_default_vehicle_header DEPENDS "${vehicle_header}" "${vehicle_text}")
add_library(ugv_default_vehicle INTERFACE)
target_include_directories(ugv_default_vehicle INTERFACE "${vehicle_header_dir}")
target_link_libraries(ugv_default_vehicle INTERFACE ugv_master_node)
add_dependencies(ugv_default_vehicle ugv_default_vehicle_header)
set_property(GLOBAL APPEND PROPERTY UGV_LIBS ugv_default_vehicle)
