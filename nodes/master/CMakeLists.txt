ugv_component(ugv_master_node PORTABLE MACHINES
  SOURCES master_node.cpp gps_input.cpp inputs.cpp telemetry.cpp
  DEPENDS ugv_can ugv_dead_reckoning ugv_geo ugv_pose_history ugv_mapper ugv_ptem ugv_guidance
          ugv_controller ugv_pwm ugv_node_common ugv_runtime
  TESTS
    tests/nodes/master_node_test.cpp
    tests/nodes/gps_input_test.cpp)
