# The host test suite: one GoogleTest binary holding every component's tests, so
# transition coverage is summed over the whole suite (see support/test_main.cpp);
# one Google Benchmark binary; in the fuzz preset, the libFuzzer targets only.
get_property(machine_libs GLOBAL PROPERTY UGV_MACHINE_LIBS)
get_property(libs GLOBAL PROPERTY UGV_LIBS)

if(UGV_FUZZ)
  set(UGV_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz target runs under ctest")
  get_property(fuzz_sources GLOBAL PROPERTY UGV_FUZZ_SOURCES)
  set(fuzz_targets "")
  foreach(src IN LISTS fuzz_sources)
    get_filename_component(stem ${src} NAME_WE)
    get_property(fuzz_lib GLOBAL PROPERTY UGV_FUZZ_LIB_${stem})
    add_executable(${stem} ${src})
    list(APPEND fuzz_targets ${stem})
    target_include_directories(${stem} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${stem} PRIVATE ugv_warnings ${fuzz_lib})
    target_link_options(${stem} PRIVATE -fsanitize=fuzzer)
    target_compile_options(${stem} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_BINARY_DIR}/corpus/${stem})
    file(MAKE_DIRECTORY ${corpus})
    set(seeds ${CMAKE_SOURCE_DIR}/tests/fuzz/seeds/${stem})
    add_test(NAME fuzz.${stem}
      COMMAND ${stem} -max_total_time=${UGV_FUZZ_SECONDS} -seed=1 -print_final_stats=1 ${corpus} ${seeds})
    set_tests_properties(fuzz.${stem} PROPERTIES TIMEOUT 600)
  endforeach()
  # What the preset's tests need (./ugv test builds this, not every library).
  add_custom_target(ugv_suite DEPENDS ${fuzz_targets})
  return()
endif()

find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

get_property(test_sources GLOBAL PROPERTY UGV_TEST_SOURCES)
get_property(portable_sources GLOBAL PROPERTY UGV_PORTABLE_TEST_SOURCES)
get_property(test_libs GLOBAL PROPERTY UGV_TEST_LIBS)

add_executable(ugv_tests support/test_main.cpp ${test_sources} ${portable_sources})
target_compile_definitions(ugv_tests PRIVATE UGV_TEST_GTEST=1
  UGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" UGV_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_include_directories(ugv_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(ugv_tests PRIVATE ugv_warnings GTest::gtest GTest::gmock
  ${libs} ${test_libs} Threads::Threads)
# Every object of every machine library, so the coverage gate sees each machine
# type even if no test references it.
foreach(lib IN LISTS machine_libs)
  target_sources(ugv_tests PRIVATE $<TARGET_OBJECTS:${lib}>)
  target_link_libraries(ugv_tests PRIVATE ${lib})
endforeach()

set(coverage_dir ${CMAKE_BINARY_DIR}/coverage)
if(UGV_SANITIZE)
  # Sanitizer build: the whole suite in one process (the gate runs inside it).
  add_test(NAME asan.unit_tests COMMAND ugv_tests)
  set_tests_properties(asan.unit_tests PROPERTIES TIMEOUT 900)
  # What the preset's tests need (./ugv test builds this, not the benchmarks):
  # the suite, and the ugv program its tool tests run.
  add_custom_target(ugv_suite DEPENDS ugv_tests)
  if(TARGET ugv)
    add_dependencies(ugv_suite ugv)
  endif()
else()
  add_test(NAME coverage_reset COMMAND ugv_tests --coverage-reset ${coverage_dir})
  set_tests_properties(coverage_reset PROPERTIES FIXTURES_SETUP unit)
  gtest_discover_tests(ugv_tests
    DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED unit ENVIRONMENT UGV_COVERAGE_DIR=${coverage_dir})
  add_test(NAME coverage_gate COMMAND ugv_tests --coverage-gate ${coverage_dir})
  set_tests_properties(coverage_gate PROPERTIES FIXTURES_CLEANUP unit)
endif()

get_property(bench_sources GLOBAL PROPERTY UGV_BENCH_SOURCES)
if(bench_sources)
  find_package(benchmark REQUIRED)
  add_executable(ugv_bench ${bench_sources})
  target_include_directories(ugv_bench PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(ugv_bench PRIVATE ugv_warnings benchmark::benchmark_main ${libs} ${machine_libs})
  target_compile_definitions(ugv_bench PRIVATE UGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(NOT UGV_SANITIZE)
    # A short run of every benchmark, so they build, run and print under ctest.
    add_test(NAME bench.smoke COMMAND ugv_bench --benchmark_min_time=0.05)
  endif()
endif()

# Further ctest entries (tools, benchmarks, images) come from the components.
get_property(extra_test_dirs GLOBAL PROPERTY UGV_EXTRA_TEST_SCRIPTS)
foreach(script IN LISTS extra_test_dirs)
  include(${script})
endforeach()
add_dependencies(ugv_tests ugv)
# The real CAN stack, in a VM (not in the sanitizer build: the VM's program is static).
if(NOT UGV_SANITIZE AND NOT UGV_FUZZ AND TARGET ugv_board_host)
  add_subdirectory(vm)
endif()
