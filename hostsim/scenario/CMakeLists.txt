# The scenario world's GPS maps NF with the vehicle's own geodesy (machines/geo);
# a vehicle file sets the master's parameters (nodes/master/vehicle_params.hpp).
if(NOT TARGET ugv_geo OR NOT TARGET ugv_master_node)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
ugv_component(ugv_hostsim_scenario
  SOURCES scenario.cpp scenario_world.cpp vehicle.cpp json_reader.cpp
  DEPENDS ugv_hostsim_world ugv_hostsim_sensors ugv_master_node ugv_default_vehicle nlohmann_json::nlohmann_json
  TESTS
    tests/hostsim/scenario_test.cpp
    tests/hostsim/thesis_scenarios_test.cpp
  BENCHMARKS
    tests/hostsim/hostsim_bench.cpp)
# Vehicle names are looked up in the source tree's vehicles/ by default.
target_compile_definitions(ugv_hostsim_scenario PRIVATE UGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
