# The Cortex-M3 board (QEMU mps2-an385) and the firmware images built on it.
add_library(ugv_board_mps2 STATIC startup.cpp board.cpp)
target_link_libraries(ugv_board_mps2 PUBLIC ugv_portable PRIVATE ugv_warnings)
target_compile_options(ugv_board_mps2 PRIVATE -fno-exceptions -fno-rtti)

# Any reference to the heap or to exceptions from the image is a link error: the
# wrapped names resolve to __wrap_<name>, which nothing defines.
set(UGV_FORBIDDEN_SYMBOLS
  malloc _malloc_r calloc _calloc_r realloc _realloc_r
  _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t
  __cxa_allocate_exception __cxa_throw __cxa_begin_catch)
set(wraps "")
foreach(sym IN LISTS UGV_FORBIDDEN_SYMBOLS)
  string(APPEND wraps ",--wrap=${sym}")
endforeach()
set(UGV_HEAP_GUARD "-Wl${wraps}" CACHE INTERNAL "linker options that make heap and exception use a link error")
set(UGV_QEMU_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/run-qemu.sh CACHE INTERNAL "")

#   ugv_firmware(<name> SOURCES ... [LIBS ...] [STACK bytes])
# builds <name>.elf for the mps2-an385 with the heap guard and prints its size.
function(ugv_firmware name)
  cmake_parse_arguments(F "" "STACK" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  if(NOT F_STACK)
    set(F_STACK 4096)
  endif()
  add_executable(${name} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE ugv_board_mps2 ${F_LIBS} ugv_warnings)
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  if(F_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${F_DEFINITIONS})
  endif()
  target_link_options(${name} PRIVATE
    -T${CMAKE_SOURCE_DIR}/boards/qemu_mps2_an385/mps2_an385.ld
    -Wl,--defsym=__stack_size=${F_STACK}
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map
    ${UGV_HEAP_GUARD})
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${CMAKE_SOURCE_DIR}/boards/qemu_mps2_an385/mps2_an385.ld)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} --format=berkeley $<TARGET_FILE:${name}>
    COMMENT "size of ${name}.elf (text = flash code+constants, data+bss = RAM incl. ${F_STACK} B stack)"
    VERBATIM)
endfunction()

# The demo image, and the same image with tracing compiled out.
ugv_firmware(demo SOURCES images/demo_main.cpp LIBS ugv_demo_node ugv_demo ugv_runtime STACK 2048)
ugv_firmware(demo_notrace
  SOURCES images/demo_main.cpp ${UGV_RUNTIME_SOURCES} ${UGV_DEMO_SOURCES} ${UGV_DEMO_NODE_SOURCES}
  DEFINITIONS UGV_TRACE=0
  STACK 2048)
target_link_libraries(demo_notrace PRIVATE ugv_portable)

# The sensor nodes; their CAN frames leave UART0 as SLCAN lines.
target_sources(ugv_board_mps2 PRIVATE slcan.cpp)
if(TARGET ugv_compass_node)
  ugv_firmware(compass_node SOURCES images/compass_node_main.cpp
    LIBS ugv_compass_node ugv_node_common ugv_nmea ugv_can ugv_runtime STACK 2048)
endif()
if(TARGET ugv_gps_lrf_node)
  # Stack: the deepest path (a scan's last line: parser, driver, scan sender,
  # CanTx, SLCAN port, plus an interrupt frame) uses about 700 bytes by
  # -fstack-usage; 1280 keeps the node within its 8 KiB of RAM.
  ugv_firmware(gps_lrf_node SOURCES images/gps_lrf_node_main.cpp
    LIBS ugv_gps_lrf_node ugv_node_common ugv_nmea ugv_scip ugv_can ugv_runtime STACK 1280)
endif()
if(TARGET ugv_master_node)
  # Stack: the same node code as master_node_pil, which measured 4260 B at the
  # deepest over the whole of thesis-obstacle-1 processor in the loop.
  ugv_firmware(master_node SOURCES images/master_node_main.cpp
    LIBS ugv_default_vehicle ugv_master_node ugv_mapper ugv_ptem ugv_pose_history ugv_guidance ugv_controller ugv_pwm
         ugv_dead_reckoning ugv_geo ugv_node_common ugv_can ugv_runtime STACK 4608)
endif()

# Processor-in-the-loop images: the same nodes with their serial ports and CAN
# controller routed through the PIL link (semihosting on two host FIFOs) to the host simulation (`ugv pil`).
add_library(ugv_board_mps2_pil STATIC pil_board.cpp)
target_link_libraries(ugv_board_mps2_pil PUBLIC ugv_board_mps2 ugv_pil_link ugv_can ugv_runtime PRIVATE ugv_warnings)
target_compile_options(ugv_board_mps2_pil PRIVATE -fno-exceptions -fno-rtti)
if(TARGET ugv_compass_node)
  ugv_firmware(compass_node_pil SOURCES images/compass_node_pil_main.cpp
    LIBS ugv_board_mps2_pil ugv_compass_node ugv_node_common ugv_nmea ugv_can ugv_pil_link ugv_runtime STACK 2048)
endif()
if(TARGET ugv_gps_lrf_node)
  ugv_firmware(gps_lrf_node_pil SOURCES images/gps_lrf_node_pil_main.cpp
    LIBS ugv_board_mps2_pil ugv_gps_lrf_node ugv_node_common ugv_nmea ugv_scip ugv_can ugv_pil_link ugv_runtime
    STACK 1536)
endif()
if(TARGET ugv_master_node)
  # Stack: 4260 B measured at the deepest over the whole of thesis-obstacle-1
  # (`ugv pil` reports it; 4096 overflowed into .bss at 13 s).
  ugv_firmware(master_node_pil SOURCES images/master_node_pil_main.cpp
    LIBS ugv_board_mps2_pil ugv_master_node ugv_mapper ugv_ptem ugv_pose_history ugv_guidance ugv_controller
         ugv_pwm ugv_dead_reckoning ugv_geo ugv_node_common ugv_can ugv_pil_link ugv_runtime STACK 4480)
endif()
