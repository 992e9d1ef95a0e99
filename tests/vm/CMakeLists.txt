# Tests against the real Linux CAN stack. This machine's kernel may have no CAN
# support, so the tests boot Debian's own kernel (linux-image-amd64, whose
# can, can-raw, can-dev and vcan modules they load) under qemu-system-x86_64 with
# a small initramfs: busybox-static and statically linked programs. The VM
# brings up vcan0 and runs the tests that need it; the result comes back on the
# serial console. `./ugv test --no-vm` leaves them out, saying so.
add_executable(ugv_vm_tests
  ${CMAKE_SOURCE_DIR}/tests/boards/socketcan_test.cpp)
target_include_directories(ugv_vm_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(ugv_vm_tests PRIVATE ugv_warnings ugv_board_host GTest::gtest GTest::gtest_main
  Threads::Threads)
# Static: the initramfs holds no C library.
target_link_options(ugv_vm_tests PRIVATE -static)
add_test(NAME vm.socketcan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-vm.sh $<TARGET_FILE:ugv_vm_tests> --gtest_color=no)
set_tests_properties(vm.socketcan PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS vm)

# The plant and the three nodes, each its own process on vcan0 (the static ugv
# program), the thesis obstacle mission at time scale UGV_VM_TIME_SCALE; the
# nodes' logs must agree, and the master's replayed on the host must match.
if(TARGET ugv_static)
  set(UGV_VM_TIME_SCALE 1 CACHE STRING "time scale of the VM mission test (ugv plant/node --time-scale)")
  add_test(NAME vm.mission
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mission-test.sh $<TARGET_FILE:ugv_static> $<TARGET_FILE:ugv>
            ${CMAKE_SOURCE_DIR}/scenarios/thesis-obstacle-1.json ${UGV_VM_TIME_SCALE})
  set_tests_properties(vm.mission PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS vm)
endif()
