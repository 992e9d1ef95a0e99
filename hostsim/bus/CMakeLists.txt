# The simulated CAN bus (docs/design.md §8, §9).
ugv_component(ugv_hostsim_bus
  SOURCES can_bus.cpp candump.cpp frame_bits.cpp
  DEPENDS ugv_can
  TESTS
    tests/hostsim/can_bus_test.cpp
    tests/hostsim/frame_bits_test.cpp
    tests/hostsim/candump_test.cpp)

# The bit-length tables are built at compile time (2048 ids x 16 DLCs): under
# the sanitizers GCC counts more operations per step and would stop short of
# its default limit of 2^25.
set_source_files_properties(frame_bits.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fconstexpr-ops-limit=1073741824>")
