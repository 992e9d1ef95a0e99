ugv_component(ugv_board_host
  SOURCES host_board.cpp serial_port.cpp serial_any_baud.cpp socketcan.cpp plant_link.cpp
  DEPENDS ugv_runtime
  TESTS tests/boards/host_board_test.cpp tests/boards/serial_port_test.cpp tests/boards/socketcan_test.cpp
        tests/boards/plant_link_test.cpp tests/boards/tx_rate_limit_test.cpp
  BENCHMARKS tests/bench/host_clock_bench.cpp)
