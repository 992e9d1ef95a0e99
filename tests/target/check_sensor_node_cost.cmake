# Runs SCENARIO processor in the loop for TIME_LIMIT simulated seconds and
# checks the sensor nodes' cost on the target (QEMU -icount: the counts are
# the same at every run): the instructions per LRF scan (gps_lrf's lrf_uart +
# scan_tx over the run / scans sent) at most MAX_PER_SCAN, and no slot of the
# compass or gps_lrf node over its budget. Variables: UGV (tools/ugv of the
# host build), IMAGES, OUT, SCENARIO, TIME_LIMIT, MAX_PER_SCAN.
execute_process(COMMAND ${UGV} pil ${SCENARIO} --images ${IMAGES} --out ${OUT} --quiet --time-limit ${TIME_LIMIT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT EXISTS ${OUT}/summary.json)
  message(FATAL_ERROR "ugv pil wrote no summary.json (exit ${rc})")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON per_scan GET "${summary}" target_instructions_per_scan)
string(JSON scans GET "${summary}" counters gps_lrf.scans_sent)
if(scans LESS 10)
  message(FATAL_ERROR "only ${scans} scans sent in ${TIME_LIMIT} s")
endif()
# CMake compares integers: the whole part.
string(REGEX REPLACE "\\..*" "" per_scan_whole "${per_scan}")
message("instructions per scan: ${per_scan} over ${scans} scans (at most ${MAX_PER_SCAN})")
if(per_scan_whole GREATER MAX_PER_SCAN)
  message(FATAL_ERROR "a scan costs ${per_scan} instructions, more than ${MAX_PER_SCAN}")
endif()
string(JSON n LENGTH "${summary}" target_slots)
math(EXPR last "${n} - 1")
set(failed "")
foreach(i RANGE ${last})
  string(JSON node GET "${summary}" target_slots ${i} node)
  string(JSON slot GET "${summary}" target_slots ${i} slot)
  string(JSON overruns GET "${summary}" target_slots ${i} overruns)
  string(JSON max GET "${summary}" target_slots ${i} max_instructions)
  if(node STREQUAL "compass" OR node STREQUAL "gps_lrf")
    message("${node} ${slot}: max ${max} instructions, ${overruns} overruns")
    if(NOT overruns EQUAL 0)
      list(APPEND failed "${node} ${slot} (${overruns})")
    endif()
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "slots over their budgets: ${failed}")
endif()
