# The simulated CAN bus (DESIGN.md §8, §9).
ugv_component(ugv_hostsim_bus
  SOURCES can_bus.cpp candump.cpp
  DEPENDS ugv_can
  TESTS
    tests/hostsim/can_bus_test.cpp
    tests/hostsim/candump_test.cpp)
