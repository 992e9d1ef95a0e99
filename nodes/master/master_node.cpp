#include "nodes/master/master_node.hpp"

#include "machines/can/can_rx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/node_monitor.hpp"
#include "machines/can/scan_receiver.hpp"
#include "machines/pose_history/pose_recorder.hpp"
#include "msg/units.hpp"
#include "nodes/common/node_beat.hpp"
#include "nodes/master/telemetry.hpp"
#include "runtime/node.hpp"

namespace ugv::nodes::master {
namespace {

namespace dr = ugv::dead_reckoning;
namespace ph = ugv::pose_history;
using controller::TankController;
using dr::DeadReckoning;
using dr::GpsAiding;
using guidance::Follower;
using guidance::VirtualTarget;
using guidance::Waypoints;
using mapper::Mapper;
using ph::PoseRecorder;
using pwm::PwmOut;

constexpr size_t kSlotCount = 7;

// The board's PWM outputs as the PwmOut machine drives them.
class BoardPwm final : public pwm::PwmSink {
 public:
  explicit BoardPwm(const Board& board) : board_(board) {}
  void set_duty(const msg::PwmDuty& duty) override {
    if (board_.write_pwm != nullptr) board_.write_pwm(board_.context, duty);
  }

 private:
  Board board_;
};

// The node object: every machine of the node and what they share. Built by
// start() from the board and the Config; the tables below say where each
// machine runs and which port feeds which.
class Master {
 public:
  Master(const rt::SlotDecl (&slots)[kSlotCount], uint32_t first_tick, can::CanPort port, const Board& board,
         const Config& config);

  // can_rx
  rt::Ring<can::CanFrame, kCanRxRing> rx_ring;
  can::CanRx can_rx{"master_can_rx"};
  can::NodeMonitor compass_mon{"compass_monitor"};
  can::NodeMonitor gps_lrf_mon{"gps_lrf_monitor"};
  CompassInput compass_in{can_rx, compass_mon, "compass_input"};
  GpsInput gps_in;
  can::ScanReceiver scan_rx{"master_scan_rx"};
  ScanInput scan_in{can_rx, gps_lrf_mon, "scan_input"};
  // can_tx
  can::CanFrame queue[kCanQueue];
  can::CanTx can_tx;
  // dead_reckoning
  EncoderInput encoders;
  DeadReckoning dead_reck;
  GpsAiding aiding;
  ph::PoseHistoryBuffer<kPoseHistory> history;
  PoseRecorder recorder{history, 5, "pose_recorder"};
  // control
  TankController tank;
  PwmOut pwm;
  BoardPwm pwm_pins;
  // nav
  Mapper mapper;
  Waypoints wps;
  VirtualTarget vt;
  Follower follower;
  NavReporter nav_report{"nav_reporter"};
  // heartbeat, telemetry
  NodeBeat beat;
  rt::Scheduler<kSlotCount> scheduler;
  Telemetry telemetry{&can_tx, &scheduler, "telemetry"};
  bool prepared = false;  // run_tick has done the boot work

  static NodeCounters node_counters(void* self);
  static uint8_t node_mode(void* self);
};

rt::Resident<Master> node;

// Budgets: the worst release measured on the target over the whole of
// thesis-obstacle-1 (`ugv pil`, instructions at 25 MHz) plus 50 %, rounded up
// to 10 us (docs/performance.md). A slow slot's release (nav, telemetry) spans
// several base ticks: the cooperative scheduler runs the fast slots of those
// ticks late (slips), the CAN ring holding their frames meanwhile.
//                      slot         period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[kSlotCount] = {
    {"can_rx",            1,      0,     460,  {&node->can_rx, &node->compass_mon, &node->gps_lrf_mon,
                                                &node->compass_in, &node->gps_in, &node->scan_rx, &node->scan_in}},
    {"can_tx",            1,      0,      30,  {&node->can_tx}},
    {"dead_reckoning",   10,      1,     890,  {&node->encoders, &node->dead_reck, &node->aiding, &node->recorder}},
    {"control",          20,      3,     470,  {&node->tank, &node->pwm}},
    {"nav",             100,      5,   28820,  {&node->mapper, &node->wps, &node->vt, &node->follower, &node->nav_report}},
    {"heartbeat",       100,      7,      40,  {&node->beat}},
    {"telemetry",      1000,      9,    6710,  {&node->telemetry}},
};

//   writer port                                          reader port
constexpr rt::ChannelDecl kChannels[] = {
    rt::wire(node->compass_in, &CompassInput::samples,    node->dead_reck, &DeadReckoning::compass),
    rt::wire(node->encoders, &EncoderInput::counts,       node->dead_reck, &DeadReckoning::encoders),
    rt::wire(node->gps_in, &GpsInput::fixes,              node->aiding, &GpsAiding::fixes),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->recorder, &PoseRecorder::pose),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->tank, &TankController::pose),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->wps, &Waypoints::pose),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->vt, &VirtualTarget::pose),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->follower, &Follower::pose),
    rt::wire(node->dead_reck, &DeadReckoning::pose_out,   node->telemetry, &Telemetry::pose),
    rt::wire(node->scan_in, &ScanInput::scans,            node->mapper, &Mapper::scans),
    rt::wire(node->mapper, &Mapper::stamps,               node->tank, &TankController::sensors),
    rt::share(node->mapper, &Mapper::field,               node->vt, &VirtualTarget::field),
    rt::share(node->mapper, &Mapper::field,               node->follower, &Follower::field),
    rt::share(node->mapper, &Mapper::track_table,         node->nav_report, &NavReporter::tracks),
    rt::wire(node->wps, &Waypoints::status_out,           node->vt, &VirtualTarget::waypoints),
    rt::wire(node->wps, &Waypoints::status_out,           node->follower, &Follower::waypoints),
    rt::wire(node->wps, &Waypoints::status_out,           node->nav_report, &NavReporter::waypoints),
    rt::wire(node->vt, &VirtualTarget::status_out,        node->follower, &Follower::vt),
    rt::wire(node->vt, &VirtualTarget::status_out,        node->nav_report, &NavReporter::vt),
    rt::wire(node->follower, &Follower::command_out,      node->tank, &TankController::command),
    rt::wire(node->follower, &Follower::command_out,      node->nav_report, &NavReporter::command),
    rt::wire(node->tank, &TankController::wheels_out,     node->pwm, &PwmOut::wheels),
    rt::wire(node->tank, &TankController::wheels_out,     node->telemetry, &Telemetry::wheels),
    rt::wire(node->nav_report, &NavReporter::report,      node->telemetry, &Telemetry::nav),
};
static_assert(rt::valid_node(kSlots, kChannels));

GpsInputConfig gps_config(const Config& config) {
  GpsInputConfig gps = config.gps;
  gps.tick_us = msg::kTickUs;
  return gps;
}

Master::Master(const rt::SlotDecl (&slots)[kSlotCount], uint32_t first_tick, can::CanPort port,
               const Board& board, const Config& config)
    : gps_in(gps_config(config), gps_lrf_mon, "gps_input"),
      can_tx(queue, port, "master_can_tx"),
      encoders(board, "encoders"),
      dead_reck(config.dead_reckoning, "dead_reckoning"),
      aiding(dead_reck, config.gps_aiding, "gps_aiding"),
      tank(config.controller, "tank_controller"),
      pwm(config.pwm, "pwm_out"),
      pwm_pins(board),
      mapper(history, config.mapper, "mapper"),
      wps(config.waypoints, "waypoints"),
      vt(config.virtual_target, "virtual_target"),
      follower(config.follower, "follower"),
      beat(&can_tx, can::id::master_heartbeat, can::id::master_status, "master_beat"),
      scheduler(slots) {
  // Receive side: the kernel/hardware filters and the handlers.
  can_rx.set_inbox(&rx_ring, kCanRxBudget);
  can_rx.add_filter(can::id::master_heartbeat, 0x7FC);  // 0x010…0x013: the heartbeats
  can_rx.add_filter(can::id::compass_heading, can::CanRx::kExactId);
  can_rx.add_filter(can::id::gps_position, 0x7FC);      // 0x200…0x203
  can_rx.add_filter(can::id::scan_begin, 0x7FC);        // 0x300…0x303
  can_rx.add_handler(can::id::compass_heartbeat, can::CanRx::kExactId, &can::NodeMonitor::on_frame, &compass_mon);
  can_rx.add_handler(can::id::gps_lrf_heartbeat, can::CanRx::kExactId, &can::NodeMonitor::on_frame, &gps_lrf_mon);
  can_rx.add_handler(can::id::compass_heading, can::CanRx::kExactId, &CompassInput::handler, &compass_in);
  can_rx.add_handler(can::id::gps_position, 0x7FC, &GpsInput::handler, &gps_in);
  scan_rx.attach(can_rx);
  scan_rx.set_sink(&ScanInput::sink, &scan_in);

  dead_reck.set_pose(config.start_x_m, config.start_y_m, config.start_heading_rad);
  pwm.set_sink(&pwm_pins);
  if (config.use_prefed) {
    Eigen::Vector2d centres[kMaxPrefed];
    double radii[kMaxPrefed];
    const uint8_t n = config.prefed_count < kMaxPrefed ? config.prefed_count : kMaxPrefed;
    for (uint8_t i = 0; i < n; ++i) {
      centres[i] = Eigen::Vector2d(config.prefed[i].x_m, config.prefed[i].y_m);
      radii[i] = config.prefed[i].radius_m;
    }
    mapper.fix_map(centres, radii, n);
  }
  wps.load(config.mission, config.mission_count);
  beat.configure(first_tick, 10, NodeBeat::Hooks{this, &Master::node_counters, &Master::node_mode});
}

// ── status ────────────────────────────────────────────────────────────────────
NodeCounters Master::node_counters(void* self) {
  const Master& n = *static_cast<const Master*>(self);
  NodeCounters c;
  c.input_errors = n.scan_rx.scans_dropped() + n.scan_in.unusable() + n.compass_in.malformed() +
                   n.can_rx.frames_malformed();
  c.can_tx_dropped = n.can_tx.frames_dropped();
  c.can_rx_lost = n.rx_ring.overflows();
  c.slot_overruns = n.scheduler.total_overruns();
  return c;
}

uint8_t Master::node_mode(void* self) {
  const Master& n = *static_cast<const Master*>(self);
  // Degraded while a sensor node is silent or the controller holds the vehicle
  // for stale data.
  if (n.can_tx.state() == can::TxState::Stalled) return 2;
  if (!n.compass_mon.alive() || !n.gps_lrf_mon.alive() || !n.encoders.fresh()) return 2;
  if (n.tank.state() == controller::TankControllerState::Safe) return 2;
  return 1;
}

}  // namespace

void start(uint32_t first_tick, can::CanPort port, const Board& board, const Config& config) {
  Master& n = node.start(kSlots, first_tick, port, board, config);
  rt::bind_channels(kSlots, kChannels);
  n.scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) {
  Master& n = *node;
  // Before the first tick's slots, outside them: the work a node does once
  // when it boots (not at start(), whose caller's stack holds the Config).
  if (!n.prepared) {
    n.prepared = true;
    n.gps_in.prepare();
  }
  n.scheduler.run_tick(tick, now_tick);
}

rt::Ring<can::CanFrame, kCanRxRing>& can_rx() { return node->rx_ring; }
rt::SchedulerCore& scheduler() { return node->scheduler; }
uint8_t slot_count() { return static_cast<uint8_t>(sizeof kSlots / sizeof kSlots[0]); }
const dr::DeadReckoning& dead_reckoning() { return node->dead_reck; }
const dr::GpsAiding& gps_aiding() { return node->aiding; }
const GpsInput& gps_input() { return node->gps_in; }
const mapper::Mapper& mapper() { return node->mapper; }
const guidance::ThreatField& threat_field() { return node->mapper.ptem(); }
const guidance::Waypoints& waypoints() { return node->wps; }
const guidance::VirtualTarget& virtual_target() { return node->vt; }
const guidance::Follower& follower() { return node->follower; }
const controller::TankController& controller() { return node->tank; }
const pwm::PwmOut& pwm_out() { return node->pwm; }
const can::NodeMonitor& compass_monitor() { return node->compass_mon; }
const can::NodeMonitor& gps_lrf_monitor() { return node->gps_lrf_mon; }

Counters counters() {
  const Master& n = *node;
  Counters c;
  c.compass_samples = n.compass_in.accepted();
  c.compass_no_clock = n.compass_in.before_clock();
  c.encoders_stale = n.encoders.stale_releases();
  c.gps_fixes = n.gps_in.counters().fixes;
  c.scans_received = n.scan_in.received();
  c.scans_dropped = n.scan_rx.scans_dropped();
  c.scans_unusable = n.scan_in.unusable();
  c.scans_mapped = n.mapper.stats().scans_mapped;
  c.can_rx_overflows = n.rx_ring.overflows();
  c.can_sent = n.can_tx.frames_sent();
  c.can_dropped = n.can_tx.frames_dropped();
  c.slot_overruns = n.scheduler.total_overruns();
  c.telemetry_reports = n.telemetry.reports();
  return c;
}

void format_status(rt::Text& out) {
  const Counters c = counters();
  const Master& n = *node;
  out.put("master node: compass samples ").num(c.compass_samples).put(" (before its clock ").num(c.compass_no_clock)
      .put("), encoder releases stale ").num(c.encoders_stale).put(", gps fixes ").num(c.gps_fixes).put(", scans received ").num(c.scans_received)
      .put(" dropped ").num(c.scans_dropped).put(" unusable ").num(c.scans_unusable).put(" mapped ")
      .num(c.scans_mapped).put(", tracks ").num(n.mapper.tracks().confirmed_count())
      .put(", waypoint ").num(n.wps.status().index).put('/').num(n.wps.status().count)
      .put(", follower ").put(n.follower.state_name()).put(", controller ").put(n.tank.state_name())
      .put(", can rx overflows ").num(c.can_rx_overflows).put(", can sent ").num(c.can_sent)
      .put(" dropped ").num(c.can_dropped).put(", slot overruns ").num(c.slot_overruns).put('\n');
}

}  // namespace ugv::nodes::master
