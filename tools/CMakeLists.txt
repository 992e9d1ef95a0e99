# The `ugv` program: one dispatcher and one <name>_command.cpp per subcommand.
# Reusable host-side code goes in ugv_tools_lib (tested in tests/tools).
ugv_component(ugv_tools_lib
  SOURCES ticklog_decode.cpp
  DEPENDS ugv_runtime
  TESTS tests/tools/cli_test.cpp)

# The bench: nodes as processes on SocketCAN, the plant, log replay and agreement.
if(TARGET ugv_hostsim_plant)
  ugv_component(ugv_tools_bench
    SOURCES bench/node_log.cpp bench/master_feed.cpp bench/bus_agreement.cpp
    DEPENDS ugv_hostsim_plant ugv_hostsim_sim ugv_hostsim_bus ugv_board_host ugv_board_sim ugv_master_node
    TESTS tests/tools/node_log_test.cpp tests/tools/bus_agreement_test.cpp tests/tools/node_cli_test.cpp
          tests/tools/master_feed_test.cpp
    COMMANDS tools/node_command.cpp tools/plant_command.cpp tools/replay_command.cpp tools/bus_command.cpp)
endif()

# Commands of the program itself; a component's own commands come with it
# (ugv_component(... COMMANDS tools/<name>_command.cpp)).
get_property(component_commands GLOBAL PROPERTY UGV_COMMAND_SOURCES)
get_property(machine_libs GLOBAL PROPERTY UGV_MACHINE_LIBS)
get_property(libs GLOBAL PROPERTY UGV_LIBS)
# The program's own objects (its commands register themselves when linked),
# shared by `ugv` and `ugv_static`.
add_library(ugv_program OBJECT main.cpp
  demo_command.cpp log_command.cpp machines_command.cpp parse_command.cpp
  ${component_commands})
target_link_libraries(ugv_program PRIVATE ugv_warnings ${libs} ${machine_libs})
# Scenario files are found in the source tree by default (ugv sim).
target_compile_definitions(ugv_program PRIVATE UGV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(ugv $<TARGET_OBJECTS:ugv_program>)
target_link_libraries(ugv PRIVATE ugv_warnings ${libs} ${machine_libs})
# Every machine object, so `ugv machines` lists every machine type.
foreach(lib IN LISTS machine_libs)
  target_sources(ugv PRIVATE $<TARGET_OBJECTS:${lib}>)
endforeach()
set_property(GLOBAL PROPERTY UGV_TOOL_PATH $<TARGET_FILE:ugv>)
# The same program statically linked, for computers (and the VM of tests/vm)
# whose C and C++ libraries are not this machine's.
if(NOT UGV_SANITIZE AND NOT UGV_FUZZ)
  add_executable(ugv_static $<TARGET_OBJECTS:ugv_program>)
  target_link_libraries(ugv_static PRIVATE ugv_warnings ${libs} ${machine_libs})
  foreach(lib IN LISTS machine_libs)
    target_sources(ugv_static PRIVATE $<TARGET_OBJECTS:${lib}>)
  endforeach()
  target_link_options(ugv_static PRIVATE -static)
endif()
