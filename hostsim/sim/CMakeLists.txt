# The closed loop of world, sensors, bus and the three nodes, and `ugv sim`.
# Needs every node: configured only when they all are.
if(TARGET ugv_master_node AND TARGET ugv_gps_lrf_node AND TARGET ugv_compass_node AND TARGET ugv_hostsim_scenario)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  ugv_component(ugv_hostsim_sim
    SOURCES simulation.cpp truth.cpp host_node_set.cpp master_config.cpp outputs.cpp campaign.cpp can_log_file.cpp
    DEPENDS ugv_hostsim_scenario ugv_hostsim_bus ugv_hostsim_report ugv_master_node ugv_gps_lrf_node
            ugv_compass_node ugv_board_host ugv_board_sim nlohmann_json::nlohmann_json Threads::Threads
    TESTS tests/hostsim/simulation_test.cpp tests/hostsim/truth_test.cpp tests/hostsim/can_log_file_test.cpp
          tests/hostsim/sim_cli_test.cpp tests/hostsim/campaign_test.cpp tests/hostsim/vehicle_test.cpp
    BENCHMARKS tests/bench/master_slots_bench.cpp tests/bench/sim_speed_bench.cpp
    COMMANDS tools/sim_command.cpp)
endif()
