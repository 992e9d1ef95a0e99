# The simulated CAN bus (DESIGN.md §8, §9).
ugv_component(ugv_hostsim_bus
  SOURCES can_bus.cpp candump.cpp frame_bits.cpp
  DEPENDS ugv_can
  TESTS
    tests/hostsim/can_bus_test.cpp
    tests/hostsim/frame_bits_test.cpp
    tests/hostsim/candump_test.cpp)
