# What the nodes share: the heartbeat/status machine, the slot-step machine,
# static storage for objects built in place.
ugv_component(ugv_node_common PORTABLE MACHINES
  SOURCES node_common.cpp
  DEPENDS ugv_can ugv_runtime)
