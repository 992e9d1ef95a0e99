ugv_component(ugv_compass_node PORTABLE MACHINES
  SOURCES compass_node.cpp
  DEPENDS ugv_node_common ugv_nmea ugv_can ugv_runtime
  TESTS
    tests/nodes/compass_node_test.cpp
    tests/nodes/slcan_test.cpp)
