# The `ugv` program: one dispatcher and one <name>_command.cpp per subcommand.
# Reusable host-side code goes in ugv_tools_lib (tested in tests/tools).
ugv_component(ugv_tools_lib
  SOURCES ticklog_decode.cpp
  DEPENDS ugv_runtime
  TESTS tests/tools/cli_test.cpp)

# Commands of the program itself; a component's own commands come with it
# (ugv_component(... COMMANDS tools/<name>_command.cpp)).
get_property(component_commands GLOBAL PROPERTY UGV_COMMAND_SOURCES)
add_executable(ugv main.cpp
  demo_command.cpp log_command.cpp machines_command.cpp parse_command.cpp
  ${component_commands})
get_property(machine_libs GLOBAL PROPERTY UGV_MACHINE_LIBS)
get_property(libs GLOBAL PROPERTY UGV_LIBS)
target_link_libraries(ugv PRIVATE ugv_warnings ${libs} ${machine_libs})
# Every machine object, so `ugv machines` lists every machine type.
foreach(lib IN LISTS machine_libs)
  target_sources(ugv PRIVATE $<TARGET_OBJECTS:${lib}>)
endforeach()
set_property(GLOBAL PROPERTY UGV_TOOL_PATH $<TARGET_FILE:ugv>)
# Scenario files are found in the source tree by default (ugv sim).
target_compile_definitions(ugv PRIVATE UGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
