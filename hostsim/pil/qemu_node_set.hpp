#pragma once
// The three nodes as their PIL firmware images, each in its own QEMU
// mps2-an385, for the closed loop of hostsim/sim (`ugv pil`). Every tick the
// host sends each node what reached its pins by then and the tick; the three
// run in parallel and answer with what they sent; the loop goes on when all
// three have answered, so a run is reproducible.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hostsim/pil/qemu_node.hpp"
#include "hostsim/sim/node_set.hpp"

namespace ugv::hostsim::pil {

struct PilOptions {
  std::filesystem::path image_dir;  // holding compass_node_pil.elf, gps_lrf_node_pil.elf, master_node_pil.elf
  QemuOptions qemu;
};

// Per slot, as measured on the target (its clock: µs of a 25 MHz core, one
// instruction per cycle, under -icount shift=0).
struct TargetSlot {
  std::string node, slot;
  uint32_t period_ticks = 0;
  uint32_t runs = 0;
  uint64_t max_instructions = 0;
  double mean_instructions = 0;
  uint64_t total_instructions = 0;
  uint32_t overruns = 0;
  double cpu_share = 0;  // of a 25 MHz core: mean instructions per ms / 25 000
};

struct TargetNode {
  std::string node;
  double clock_ratio = 0;  // the calibration loop: measured / known instructions
  uint64_t link_bytes_to_node = 0, link_bytes_from_node = 0;
  uint32_t link_dropped_host = 0, link_gaps_host = 0;  // frames the host refused
  uint32_t link_dropped_node = 0, link_gaps_node = 0;  // frames the node refused
  uint32_t trace_dropped = 0;                          // records the node's trace buffer lost
  uint32_t stack_used = 0, stack_size = 0;             // bytes: the deepest since reset, the stack's size
  double cpu_share = 0;
  double wait_s = 0;  // wall seconds the host waited for this node's answers (after the nodes before it)
};

class QemuNodeSet final : public sim::NodeSet {
 public:
  explicit QemuNodeSet(const PilOptions& options);
  ~QemuNodeSet() override;

  void start(const sim::NodeSetup& setup) override;
  uint64_t compass_rx(const std::vector<uint8_t>& bytes) override;
  uint64_t gps_rx(const std::vector<uint8_t>& bytes) override;
  uint64_t lrf_rx(const std::vector<uint8_t>& bytes) override;
  void master_can_rx(const can::CanFrame& frame) override;
  void run_tick(uint64_t k, bool probe, bool points, std::string& lrf_commands,
                std::vector<std::pair<float, float>>& laser_hits) override;
  sim::MasterTick master_tick() const override { return master_tick_; }
  sim::MasterProbe probe() const override { return probe_; }
  sim::NodeFinal finish() override;

  // After finish().
  const std::vector<TargetSlot>& target_slots() const { return target_slots_; }
  const std::vector<TargetNode>& target_nodes() const { return target_nodes_; }

 private:
  void bytes_to(QemuNode& node, uint8_t port, const std::vector<uint8_t>& bytes);
  void handle_common(const Frame& f, int bus_node, rt::TickLogBase* log);

  PilOptions options_;
  std::unique_ptr<QemuNode> compass_, gps_lrf_, master_;
  sim::NodeSetup setup_;
  sim::MasterTick master_tick_;
  sim::MasterProbe probe_;
  std::vector<TargetSlot> target_slots_;
  std::vector<TargetNode> target_nodes_;
};

}  // namespace ugv::hostsim::pil
