ugv_component(ugv_gps_lrf_node PORTABLE MACHINES
  SOURCES gps_lrf_node.cpp
  DEPENDS ugv_node_common ugv_nmea ugv_scip ugv_can ugv_runtime
  TESTS
    tests/nodes/gps_lrf_node_test.cpp
    tests/nodes/gps_lrf_hostsim_test.cpp  # against hostsim's URG-04LX
  TEST_DEPENDS ugv_hostsim_sensors)
