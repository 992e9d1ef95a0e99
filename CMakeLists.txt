cmake_minimum_required(VERSION 3.25)
project(ugvnav VERSION 0.1.0 LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UGV_DEBUG_CHECKS "Trap on runtime faults (illegal transitions, failed checks)" ON)
option(UGV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UGV_TRACE "Record transitions into the TickLog" ON)
option(UGV_FUZZ "Build the libFuzzer targets only (clang)" OFF)

if(CMAKE_CROSSCOMPILING AND UGV_TARGET_CORTEX_M3)
  set(UGV_TARGET "cortex-m3")
else()
  set(UGV_TARGET "host")
endif()
message(STATUS "ugvnav target: ${UGV_TARGET}")

if(UGV_FUZZ)
  # -fno-sanitize=vptr: the portable libraries have no RTTI, so the vptr check
  # would take its slow path on every call into a machine.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(UGV_SANITIZE)
  # -fno-sanitize=vptr: the portable libraries are built without RTTI, and the
  # vptr check cannot identify their objects from host code that has it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sources are named relative to the repository in diagnostics and images.
add_compile_options(-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=)

include(cmake/ugv.cmake)

add_subdirectory(runtime)
add_subdirectory(msg)
ugv_add_children(machines)
ugv_add_children(nodes)
add_subdirectory(boards)
if(UGV_TARGET STREQUAL "host")
  if(EXISTS ${CMAKE_SOURCE_DIR}/hostsim/CMakeLists.txt)
    add_subdirectory(hostsim)
  endif()
  add_subdirectory(tools)
  enable_testing()
  add_subdirectory(tests)
else()
  enable_testing()
  add_subdirectory(tests/target)
endif()
