set(UGV_NMEA_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/nmea_fields.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nmea_parser.cpp
  CACHE INTERNAL "NMEA parser sources (for images built with their own trace setting)")
ugv_component(ugv_nmea PORTABLE MACHINES
  SOURCES ${UGV_NMEA_SOURCES}
  DEPENDS ugv_runtime
  PORTABLE_TESTS
    tests/nmea/nmea_fields_test.cpp
    tests/nmea/nmea_parser_test.cpp
  BENCHMARKS tests/bench/nmea_bench.cpp)

# JSON lines for `ugv parse nmea` (host only; the code lives in tools/nmea so
# that machines/ holds target code alone).
ugv_component(ugv_nmea_host
  SOURCES
    ${CMAKE_SOURCE_DIR}/tools/nmea/nmea_json.cpp
    ${CMAKE_SOURCE_DIR}/tools/nmea/nmea_parse.cpp
  DEPENDS ugv_nmea
  TESTS
    tests/nmea/nmea_json_test.cpp
    tests/nmea/nmea_cli_test.cpp
  FUZZERS tests/fuzz/nmea_fuzz.cpp)
if(TARGET ugv_nmea_host)
  # tools/parse_command.cpp offers `parse nmea` only when this library is linked.
  target_compile_definitions(ugv_nmea_host INTERFACE UGV_HAVE_NMEA_JSON=1)
  if(UGV_FUZZ)
    # The parser is built without RTTI: UBSan's vptr check cannot identify it and
    # would take its slow path on every byte fed from here.
    target_compile_options(ugv_nmea_host PRIVATE -fno-sanitize=vptr)
  endif()
endif()

