# Tests on the Cortex-M3 target, run under QEMU (mps2-an385) by ctest.
get_property(portable_sources GLOBAL PROPERTY UGV_PORTABLE_TEST_SOURCES)
get_property(machine_libs GLOBAL PROPERTY UGV_MACHINE_LIBS)
get_property(libs GLOBAL PROPERTY UGV_LIBS)

ugv_firmware(runtime_selftest
  SOURCES selftest_main.cpp harness.cpp interrupt_ring_test.cpp ${portable_sources}
  LIBS ${libs} ${machine_libs}
  STACK 65536)  # test fixtures live on the stack; the images of the nodes keep theirs small
target_include_directories(runtime_selftest PRIVATE ${CMAKE_SOURCE_DIR})

ugv_firmware(uart_selftest SOURCES uart_main.cpp LIBS ugv_demo ugv_runtime STACK 2048)

add_executable(heap_violation EXCLUDE_FROM_ALL heap_violation.cpp)
target_link_libraries(heap_violation PRIVATE ugv_board_mps2 ugv_runtime)
target_link_options(heap_violation PRIVATE -T${CMAKE_SOURCE_DIR}/boards/qemu_mps2_an385/mps2_an385.ld ${UGV_HEAP_GUARD})

set(UGV_HOST_BUILD_DIR ${CMAKE_SOURCE_DIR}/build/host CACHE PATH "host build holding tools/ugv (for the log comparison)")
set(qemu ${UGV_QEMU_RUNNER})

add_test(NAME target.runtime_selftest COMMAND ${qemu} $<TARGET_FILE:runtime_selftest>)
set_tests_properties(target.runtime_selftest PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION " 0 failed")

add_test(NAME target.uart_interrupt_rx
# QEMU's CMSDK UART drops what arrives before the guest has enabled its
# receiver, and QEMU may read its input before that (it sometimes takes seconds
# to start on a loaded host): the two lines come after 3 s, and again every 2 s
# until the image has taken them and exited (it stops at the second line).
  COMMAND sh -c "(sleep 3; for i in 1 2 3 4 5 6; do printf 'junk$SET,12\\n$SET,77\\n' || exit 0; sleep 2; done) | UGV_QEMU_SERIAL=stdio ${qemu} $<TARGET_FILE:uart_selftest>")
set_tests_properties(target.uart_interrupt_rx PROPERTIES TIMEOUT 60)

add_test(NAME target.demo_log_equals_host
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_demo_logs.sh ${qemu} $<TARGET_FILE:demo>
          ${UGV_HOST_BUILD_DIR}/tools/ugv ${CMAKE_BINARY_DIR}/demo-compare)
set_tests_properties(target.demo_log_equals_host PROPERTIES TIMEOUT 120)

add_test(NAME target.trace_compiled_out
  COMMAND ${CMAKE_COMMAND} -DNM=arm-none-eabi-nm -DSIZE=${CMAKE_SIZE}
          -DON=$<TARGET_FILE:demo> -DOFF=$<TARGET_FILE:demo_notrace>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_trace_off.cmake)

add_test(NAME target.heap_guard_refuses_malloc_and_new
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=heap_violation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_link_failure.cmake)
set_tests_properties(target.heap_guard_refuses_malloc_and_new PROPERTIES RUN_SERIAL TRUE)

# Node images within their budgets (issue targets: sensor nodes 32 KiB / 8 KiB).
foreach(node IN ITEMS compass_node gps_lrf_node)
  if(TARGET ${node})
    add_test(NAME target.${node}_budget
      COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:${node}> -DNAME=${node}
              -DFLASH_MAX=32768 -DRAM_MAX=8192 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_budget.cmake)
  endif()
endforeach()
# The master node: 128 KiB of flash, 32 KiB of RAM (stack included).
if(TARGET master_node)
  add_test(NAME target.master_node_budget
    COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:master_node> -DNAME=master_node
            -DFLASH_MAX=131072 -DRAM_MAX=32768 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_budget.cmake)
endif()
# The node images run: their frames leave as SLCAN lines (wall-clock bounded
# runs; -icount skips idle time, so a few seconds carry many seconds of ticks).
foreach(spec IN ITEMS "compass_node;011;501" "gps_lrf_node;012;502" "master_node;010;600;605")
  list(POP_FRONT spec node)
  if(TARGET ${node})
    add_test(NAME target.${node}_sends_frames
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_slcan.sh ${qemu} $<TARGET_FILE:${node}> 5 1 ${spec})
    set_tests_properties(target.${node}_sends_frames PROPERTIES TIMEOUT 60)
  endif()
endforeach()

# Processor in the loop (the host build's tools/ugv and unit tests drive these images).
foreach(spec IN ITEMS "compass_node_pil;32768;8192" "gps_lrf_node_pil;32768;8192" "master_node_pil;131072;32768")
  list(POP_FRONT spec node flash ram)
  if(TARGET ${node})
    add_test(NAME target.${node}_budget
      COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:${node}> -DNAME=${node}
              -DFLASH_MAX=${flash} -DRAM_MAX=${ram} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_budget.cmake)
  endif()
endforeach()
if(TARGET compass_node_pil AND TARGET gps_lrf_node_pil AND TARGET master_node_pil)
  set(pil_images ${CMAKE_BINARY_DIR}/boards/qemu_mps2_an385)
  # The compass image in lockstep against the host-linked node (tests/pil/qemu_compass_test.cpp).
  add_test(NAME target.pil_compass_lockstep
    COMMAND ${CMAKE_COMMAND} -E env UGV_PIL_IMAGES=${pil_images}
            ${UGV_HOST_BUILD_DIR}/tests/ugv_tests --gtest_filter=PilQemu.*)
  set_tests_properties(target.pil_compass_lockstep PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "SKIPPED")
  # thesis-obstacle-1 processor in the loop against ugv sim, same seed: the whole
  # mission (~16 wall seconds for its 79 s on a 2-core machine, the link moving a
  # buffer per semihosting trap).
  set(UGV_PIL_TEST_SECONDS 0 CACHE STRING "simulated seconds of the PIL comparison in the suite (0: the whole mission)")
  set(pil_limit "")
  if(UGV_PIL_TEST_SECONDS GREATER 0)
    set(pil_limit -DTIME_LIMIT=${UGV_PIL_TEST_SECONDS})
  endif()
  add_test(NAME target.pil_thesis_obstacle_1_matches_sim
    COMMAND ${CMAKE_COMMAND} -DUGV=${UGV_HOST_BUILD_DIR}/tools/ugv -DIMAGES=${pil_images}
            -DOUT=${CMAKE_BINARY_DIR}/pil-compare -DSCENARIO=thesis-obstacle-1 ${pil_limit}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_pil_sim.cmake)
  set_tests_properties(target.pil_thesis_obstacle_1_matches_sim PROPERTIES TIMEOUT 600)
  # The sensor nodes' cost on the target over the first 10 s of thesis-obstacle-1
  # (~3 wall seconds): at most 150 000 instructions per LRF scan (decoded and
  # packed), no compass or gps_lrf slot over its budget.
  add_test(NAME target.pil_sensor_nodes_within_budget
    COMMAND ${CMAKE_COMMAND} -DUGV=${UGV_HOST_BUILD_DIR}/tools/ugv -DIMAGES=${pil_images}
            -DOUT=${CMAKE_BINARY_DIR}/pil-sensor-cost -DSCENARIO=thesis-obstacle-1 -DTIME_LIMIT=10
            -DMAX_PER_SCAN=150000 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sensor_node_cost.cmake)
  set_tests_properties(target.pil_sensor_nodes_within_budget PROPERTIES TIMEOUT 300)
endif()

# What the mapper's stages cost on the target, in instructions (-icount shift=0:
# deterministic), against per-scan budgets; the image also checks that the
# cylinders of its scene are mapped where they stand.
if(TARGET ugv_mapper)
  ugv_firmware(mapper_cycles SOURCES mapper_cycles_main.cpp
    LIBS ugv_mapper ugv_ptem ugv_pose_history ugv_runtime STACK 8192)
  target_include_directories(mapper_cycles PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME target.mapper_cycles
    COMMAND ${CMAKE_COMMAND} -E env UGV_QEMU_ICOUNT_SHIFT=0 ${qemu} $<TARGET_FILE:mapper_cycles>)
  set_tests_properties(target.mapper_cycles PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "mapper cycles: PASS")
endif()
