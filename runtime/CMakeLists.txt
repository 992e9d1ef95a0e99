set(UGV_RUNTIME_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/clock.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coverage.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fault.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/machine.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scheduler.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ticklog.cpp
  CACHE INTERNAL "runtime sources (for images built with their own trace setting)")

ugv_component(ugv_runtime PORTABLE
  SOURCES ${UGV_RUNTIME_SOURCES}
  TESTS
    tests/runtime/machine_death_test.cpp
    tests/runtime/ring_thread_test.cpp
    tests/runtime/ticklog_decode_test.cpp
  PORTABLE_TESTS
    tests/runtime/machine_test.cpp
    tests/runtime/node_test.cpp
    tests/runtime/scheduler_test.cpp
    tests/runtime/rate_transition_test.cpp
    tests/runtime/ring_test.cpp
    tests/runtime/ticklog_test.cpp
    tests/runtime/text_test.cpp)
