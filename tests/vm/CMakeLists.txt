# Tests against the real Linux CAN stack. This machine's kernel may have no CAN
# support, so the test boots Debian's own kernel (linux-image-amd64, whose
# can, can-raw, can-dev and vcan modules it loads) under qemu-system-x86_64 with
# a small initramfs: busybox-static and a statically linked test program. The
# VM brings up vcan0 and runs the tests that need it; the result comes back on
# the serial console. `./ugv test --no-vm` leaves it out, saying so.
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
