# Conventions shared by every component (folder = component = namespace).
#
#   ugv_component(<name>
#     [PORTABLE]            target-independent (runtime/, machines/, nodes/): built for
#                           host and Cortex-M3, no exceptions, no RTTI, no heap
#     [MACHINES]            holds machines: linked whole into the test binary so the
#                           coverage gate sees every machine type
#     SOURCES ...           library sources (none: header-only)
#     DEPENDS ...           other components / libraries
#     TESTS ...             GoogleTest sources (host only)
#     PORTABLE_TESTS ...    tests written with tests/portable/ugv_test.hpp: run under
#                           GoogleTest on the host and on the target under QEMU
#     TEST_DEPENDS ...      extra libraries the tests need
#     BENCHMARKS ...        Google Benchmark sources, linked into one `ugv_bench` (host)
#     COMMANDS ...          `ugv` subcommands (tools/<name>_command.cpp) that need
#                           this component; compiled into `ugv` only when it is configured
#     FUZZERS ...           libFuzzer targets (one LLVMFuzzerTestOneInput per file),
#                           built by the `fuzz` preset, run for a bounded time by ctest)
#
# -DUGV_COMPONENTS="demo;nmea" limits the machines/ and nodes/ folders configured
# (to work on one component while another is half-written); default: all.

find_path(UGV_EIGEN3_INCLUDE_DIR Eigen/Core
          PATHS /usr/include/eigen3 /usr/local/include/eigen3
          NO_CMAKE_FIND_ROOT_PATH)

add_library(ugv_warnings INTERFACE)
target_compile_options(ugv_warnings INTERFACE -Wall -Wextra -Werror)

add_library(ugv_portable INTERFACE)
target_include_directories(ugv_portable INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_definitions(ugv_portable INTERFACE
  EIGEN_NO_MALLOC EIGEN_NO_IO
  UGV_DEBUG_CHECKS=$<BOOL:${UGV_DEBUG_CHECKS}>)
if(UGV_EIGEN3_INCLUDE_DIR)
  target_include_directories(ugv_portable SYSTEM INTERFACE ${UGV_EIGEN3_INCLUDE_DIR})
endif()

add_library(ugv_host_only INTERFACE)
target_include_directories(ugv_host_only INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_definitions(ugv_host_only INTERFACE UGV_DEBUG_CHECKS=$<BOOL:${UGV_DEBUG_CHECKS}>)

function(ugv_component name)
  cmake_parse_arguments(C "PORTABLE;MACHINES" "" "SOURCES;DEPENDS;TESTS;PORTABLE_TESTS;TEST_DEPENDS;BENCHMARKS;FUZZERS;COMMANDS" ${ARGN})
  if(NOT C_PORTABLE AND NOT UGV_TARGET STREQUAL "host")
    return()
  endif()
  if(C_SOURCES)
    add_library(${name} STATIC ${C_SOURCES})
    target_link_libraries(${name} PRIVATE ugv_warnings)
    set(scope PUBLIC)
  else()
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  if(C_PORTABLE)
    target_link_libraries(${name} ${scope} ugv_portable)
    if(C_SOURCES)
      target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
      target_compile_definitions(${name} PUBLIC UGV_TRACE=$<BOOL:${UGV_TRACE}>)
    endif()
  else()
    target_link_libraries(${name} ${scope} ugv_host_only)
  endif()
  if(C_DEPENDS)
    target_link_libraries(${name} ${scope} ${C_DEPENDS})
  endif()
  if(C_MACHINES)
    set_property(GLOBAL APPEND PROPERTY UGV_MACHINE_LIBS ${name})
  else()
    set_property(GLOBAL APPEND PROPERTY UGV_LIBS ${name})
  endif()
  foreach(t IN LISTS C_TESTS)
    set_property(GLOBAL APPEND PROPERTY UGV_TEST_SOURCES ${CMAKE_SOURCE_DIR}/${t})
  endforeach()
  foreach(t IN LISTS C_PORTABLE_TESTS)
    set_property(GLOBAL APPEND PROPERTY UGV_PORTABLE_TEST_SOURCES ${CMAKE_SOURCE_DIR}/${t})
  endforeach()
  foreach(t IN LISTS C_BENCHMARKS)
    set_property(GLOBAL APPEND PROPERTY UGV_BENCH_SOURCES ${CMAKE_SOURCE_DIR}/${t})
  endforeach()
  foreach(t IN LISTS C_COMMANDS)
    set_property(GLOBAL APPEND PROPERTY UGV_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/${t})
  endforeach()
  foreach(t IN LISTS C_FUZZERS)
    set_property(GLOBAL APPEND PROPERTY UGV_FUZZ_SOURCES ${CMAKE_SOURCE_DIR}/${t})
    # A fuzz target links its own component (and what that depends on) only.
    get_filename_component(stem ${t} NAME_WE)
    set_property(GLOBAL PROPERTY UGV_FUZZ_LIB_${stem} ${name})
  endforeach()
  if(C_TEST_DEPENDS)
    set_property(GLOBAL APPEND PROPERTY UGV_TEST_LIBS ${C_TEST_DEPENDS})
  endif()
endfunction()

# Adds every child folder of <dir> that has a CMakeLists.txt, in name order, so a
# new machine is a new folder and nothing else.
function(ugv_add_children dir)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_SOURCE_DIR}/${dir} ${CMAKE_SOURCE_DIR}/${dir}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    # nodes/common is what every node builds on: never left out.
    if(DEFINED UGV_COMPONENTS AND NOT UGV_COMPONENTS STREQUAL "" AND NOT child IN_LIST UGV_COMPONENTS
       AND NOT "${dir}/${child}" STREQUAL "nodes/common")
      continue()
    endif()
    if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/${child}/CMakeLists.txt)
      add_subdirectory(${dir}/${child})
    endif()
  endforeach()
endfunction()
