// The machines every node may use, registered once for the coverage gate.
#include "nodes/common/node_beat.hpp"
#include "nodes/common/slot_step.hpp"

UGV_REGISTER_MACHINE(ugv::nodes::NodeBeat);
UGV_REGISTER_MACHINE(ugv::nodes::SlotStep);
