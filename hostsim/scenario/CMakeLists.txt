# The scenario world's GPS maps NF with the vehicle's own geodesy (machines/geo).
if(NOT TARGET ugv_geo)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
ugv_component(ugv_hostsim_scenario
  SOURCES scenario.cpp scenario_world.cpp
  DEPENDS ugv_hostsim_world ugv_hostsim_sensors nlohmann_json::nlohmann_json
  TESTS
    tests/hostsim/scenario_test.cpp
    tests/hostsim/thesis_scenarios_test.cpp
  BENCHMARKS
    tests/hostsim/hostsim_bench.cpp)
