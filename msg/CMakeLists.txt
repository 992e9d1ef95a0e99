# The message vocabulary (header-only): what machines and nodes exchange.
ugv_component(ugv_msg PORTABLE
  PORTABLE_TESTS tests/msg/units_test.cpp)
