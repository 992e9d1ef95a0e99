ugv_component(ugv_can PORTABLE MACHINES
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/can_tx.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/can_rx.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scan_sender.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/scan_receiver.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/node_monitor.cpp
  DEPENDS ugv_runtime
  TESTS
    tests/can/dbc_test.cpp
    tests/can/codec_test.cpp
    tests/can/bus_load_test.cpp
    tests/can/stuffing_search_test.cpp
  PORTABLE_TESTS
    tests/can/bit_length_test.cpp
    tests/can/message_map_test.cpp
    tests/can/can_tx_rx_test.cpp
    tests/can/scan_test.cpp
    tests/can/node_monitor_test.cpp
  BENCHMARKS
    tests/bench/can_bench.cpp)
