# Plots and reports of simulated runs: SVG writer, contour lines of a field,
# the trajectory map and time plots. Standard library only.
ugv_component(ugv_hostsim_report
  SOURCES svg.cpp contour.cpp plots.cpp
  TESTS
    tests/hostsim/report_test.cpp)
