# The simulated sensors. With the geo component they also get the GPS mapping
# built on the vehicle's own geodesy (LocalFrameMapping), and with the nmea and
# scip components the test that reads every stream with the vehicle's parsers;
# a build limited to other components leaves them out.
set(sensor_sources uart.cpp scip.cpp nmea_format.cpp geo_mapping.cpp lrf.cpp compass.cpp gps.cpp)
set(sensor_depends ugv_hostsim_world)
set(sensor_tests
  tests/hostsim/uart_test.cpp
  tests/hostsim/scip_test.cpp
  tests/hostsim/lrf_test.cpp
  tests/hostsim/lrf_bitrate_test.cpp
  tests/hostsim/nmea_format_test.cpp
  tests/hostsim/compass_test.cpp
  tests/hostsim/gps_test.cpp)
set(sensor_test_depends)
if(TARGET ugv_geo)
  list(APPEND sensor_sources local_frame_mapping.cpp)
  list(APPEND sensor_depends ugv_geo)
  list(APPEND sensor_tests tests/hostsim/local_frame_mapping_test.cpp)
  if(TARGET ugv_nmea AND TARGET ugv_scip)
    list(APPEND sensor_tests tests/hostsim/streams_parse_test.cpp)
    list(APPEND sensor_test_depends ugv_nmea ugv_scip)
  endif()
endif()

ugv_component(ugv_hostsim_sensors
  SOURCES ${sensor_sources}
  DEPENDS ${sensor_depends}
  TESTS ${sensor_tests}
  TEST_DEPENDS ${sensor_test_depends})
