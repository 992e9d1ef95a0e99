# Processor in the loop, host side: the nodes' PIL images in QEMU, linked to the
# closed loop of hostsim/sim over their serial link; `ugv pil`.
if(TARGET ugv_hostsim_sim)
  ugv_component(ugv_hostsim_pil
    SOURCES qemu_node.cpp qemu_node_set.cpp
    DEPENDS ugv_pil_link ugv_hostsim_sim
    TESTS tests/pil/qemu_compass_test.cpp
    TEST_DEPENDS ugv_compass_node ugv_hostsim_sensors
    COMMANDS tools/pil_command.cpp)
endif()
