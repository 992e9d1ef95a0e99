if(TARGET ugv_hostsim_sim)
  ugv_component(ugv_hostsim_plant
    SOURCES pty.cpp pty_baud.cpp plant.cpp
    DEPENDS ugv_hostsim_sim ugv_hostsim_scenario ugv_board_host ugv_can
    TESTS tests/hostsim/pty_test.cpp)
endif()
