// The machines every node may use, registered once for the coverage gate.
#include "nodes/common/node_beat.hpp"

UGV_REGISTER_MACHINE(ugv::nodes::NodeBeat);
