# The simulated world the nodes run against (docs/design.md §9). Host only: these
# components use the full C++ library and throw on bad input.
#   world/     RNG streams, geometry and ray casting, tank kinematics, the world's state history
#   sensors/   UART pacing and the byte streams of the LRF (SCIP 2.0), compass and GPS (NMEA)
#   scenario/  scenario files: schema, loader and its errors
#   bus/       the CAN bus: arbitration, bit timing, bus load, candump logs
#   report/    SVG plots of a run
#   sim/       the closed loop of world, sensors, bus and nodes; ugv sim
#   plant/     the world in real time for nodes running as processes: ptys for the
#              sensor lines, drive frames on a SocketCAN interface; ugv plant
add_subdirectory(world)
add_subdirectory(sensors)
add_subdirectory(scenario)
add_subdirectory(bus)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(pil)
add_subdirectory(plant)
