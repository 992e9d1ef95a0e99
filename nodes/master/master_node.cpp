#include "nodes/master/master_node.hpp"

#include <new>

#include "machines/can/can_rx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/node_monitor.hpp"
#include "machines/can/scan_receiver.hpp"
#include "machines/can/signal_codec.hpp"
#include "machines/pose_history/pose_recorder.hpp"
#include "machines/ptem/ptem.hpp"
#include "nodes/common/node_beat.hpp"
#include "nodes/common/slot_step.hpp"
#include "nodes/master/telemetry.hpp"


namespace ugv::nodes::master {
namespace {

namespace dr = ugv::dead_reckoning;
namespace ph = ugv::pose_history;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// The CanTx is built before start() knows the board's port: it sends through
// this forwarder to whatever port start() was given.
can::CanPort g_port{};
bool forward(void*, const can::CanFrame& frame) {
  return g_port.try_send != nullptr && g_port.try_send(g_port.context, frame);
}
Board g_board{};
bool g_use_prefed = false;  // the only part of the Config needed after start()
uint32_t g_tick = 0;  // the tick being run: the can_rx handlers write with it
bool g_encoders_fresh = false;  // the board's last read_encoders
bool g_prepared = false;        // run_tick has done the boot work

Storage<rt::Ring<can::CanFrame, kCanRxRing>> g_rx_storage;
rt::Ring<can::CanFrame, kCanRxRing>& g_rx = g_rx_storage.object;
can::CanFrame g_queue[kCanQueue];

void read_encoders(void*, uint32_t);
void fan_out_pose(void*, uint32_t);
void fan_out_control(void*, uint32_t);
void fan_out_nav(void*, uint32_t);

// ── the machines ──────────────────────────────────────────────────────────────
can::CanRx can_rx_m{"master_can_rx"};
can::NodeMonitor compass_mon{"compass_monitor"};
can::NodeMonitor gps_lrf_mon{"gps_lrf_monitor"};
GpsInput gps_in{GpsInputConfig{}, gps_lrf_mon, "gps_input"};
can::ScanReceiver scan_rx{"master_scan_rx"};
can::CanTx can_tx{g_queue, can::CanPort{nullptr, &forward}, "master_can_tx"};

SlotStep encoder_step{&read_encoders, nullptr, "encoders"};
dr::DeadReckoning dead_reck{dr::DeadReckoningParams{}, "dead_reckoning"};
dr::GpsAiding aiding{dead_reck, dr::GpsAidingParams{}, "gps_aiding"};
SlotStep pose_step{&fan_out_pose, nullptr, "pose_fan_out"};
ph::PoseHistoryBuffer<kPoseHistory> history;
ph::PoseRecorder recorder{history, 5, "pose_recorder"};

controller::TankController tank{controller::TankControllerParams{}, "tank_controller"};
pwm::PwmOut pwm_m{pwm::PwmOutParams{}, "pwm_out"};
SlotStep control_step{&fan_out_control, nullptr, "control_fan_out"};

mapper::Mapper mapper_m{history, mapper::MapperConfig{}, "mapper"};
guidance::Waypoints wps{guidance::WaypointsParams{}, "waypoints"};
guidance::VirtualTarget vt{guidance::VirtualTargetParams{}, "virtual_target"};
guidance::Follower follower_m{guidance::FollowerParams{}, "follower"};
SlotStep nav_step{&fan_out_nav, nullptr, "nav_fan_out"};

NodeBeat beat{&can_tx, can::id::master_heartbeat, can::id::master_status, "master_beat"};
Telemetry telemetry_m{"telemetry"};

// ── the schedule ──────────────────────────────────────────────────────────────
enum Slot : uint8_t { kCanRxSlot, kCanTxSlot, kDrSlot, kControlSlot, kNavSlot, kBeatSlot, kTelemetrySlot };
// Budgets: the worst release measured on the target over the whole of
// thesis-obstacle-1 (`ugv pil`, instructions at 25 MHz) plus 50 %, rounded up
// to 10 us: can_rx 7 575, can_tx 450, dead_reckoning 14 775, control 7 800,
// nav 480 200, heartbeat 600, telemetry 111 800 instructions. A slow slot's
// release (nav, telemetry) spans several base ticks: the cooperative scheduler
// runs the fast slots of those ticks late (slips), the CAN ring holding their
// frames meanwhile.
//                      slot         period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[] = {
    {"can_rx",            1,      0,     460,  {&can_rx_m, &compass_mon, &gps_lrf_mon, &gps_in, &scan_rx}},
    {"can_tx",            1,      0,      30,  {&can_tx}},
    {"dead_reckoning",   10,      1,     890,  {&encoder_step, &dead_reck, &aiding, &pose_step, &recorder}},
    {"control",          20,      3,     470,  {&tank, &pwm_m, &control_step}},
    {"nav",             100,      5,   28820,  {&mapper_m, &wps, &vt, &follower_m, &nav_step}},
    {"heartbeat",       100,      7,      40,  {&beat}},
    {"telemetry",      1000,      9,    6710,  {&telemetry_m}},
};
static_assert(rt::valid_schedule(kSlots));
rt::Scheduler<7> g_scheduler{kSlots};

// ── the crossings between slots ───────────────────────────────────────────────
rt::RateTransition<dr::CompassSample> rt_compass{kSlots[kCanRxSlot], kSlots[kDrSlot]};
rt::RateTransition<dr::GpsFix> rt_gps{kSlots[kCanRxSlot], kSlots[kDrSlot]};
rt::RateTransition<mapper::Scan> rt_scan{kSlots[kCanRxSlot], kSlots[kNavSlot]};
rt::RateTransition<ph::Pose> rt_pose_history{kSlots[kDrSlot], kSlots[kDrSlot]};
rt::RateTransition<guidance::Pose> rt_pose_nav{kSlots[kDrSlot], kSlots[kNavSlot]};
rt::RateTransition<guidance::Pose> rt_pose_control{kSlots[kDrSlot], kSlots[kControlSlot]};
rt::RateTransition<dr::Pose> rt_pose_telemetry{kSlots[kDrSlot], kSlots[kTelemetrySlot]};
rt::RateTransition<guidance::GuidanceCommand> rt_command{kSlots[kNavSlot], kSlots[kControlSlot]};
rt::RateTransition<controller::SensorStamps> rt_stamps{kSlots[kNavSlot], kSlots[kControlSlot]};
rt::RateTransition<NavReport> rt_nav_report{kSlots[kNavSlot], kSlots[kTelemetrySlot]};
rt::RateTransition<ControlReport> rt_control_report{kSlots[kControlSlot], kSlots[kTelemetrySlot]};

uint32_t g_scan_seq = 0;

struct InputCounters {
  uint32_t compass_samples = 0;
  uint32_t compass_no_clock = 0;
  uint32_t compass_malformed = 0;
  uint32_t encoders_stale = 0;
  uint32_t scans_received = 0;
  uint32_t scans_unusable = 0;
};
InputCounters g_in{};

// ── CAN receive handlers (in the can_rx slot) ─────────────────────────────────
void on_compass(void*, const can::CanFrame& f) {
  if (f.dlc != can::message(can::id::compass_heading).dlc) {
    ++g_in.compass_malformed;
    return;
  }
  if (!compass_mon.clock_known()) {
    ++g_in.compass_no_clock;
    return;
  }
  const uint32_t node_us = static_cast<uint32_t>(can::unpack_raw(f, can::compass_heading::sample_time_us));
  dr::CompassSample s;
  s.heading_rad = dr::wrap_pi(can::unpack(f, can::compass_heading::heading_deg) * kDegToRad);
  s.sample_tick = tick_of_local_us(g_tick, compass_mon.to_local_us(node_us), kTickUs);
  rt_compass.write(g_tick, s);
  ++g_in.compass_samples;
}

void on_scan(void*, const can::LaserScan& in) {
  ++g_in.scans_received;
  if (!gps_lrf_mon.clock_known() || in.count > mapper::kMaxReturns) {
    ++g_in.scans_unusable;
    return;
  }
  // Converted straight into the transition's back buffer: a second 1.4 KiB
  // copy is more than the master's RAM allows.
  mapper::Scan& s = rt_scan.begin_write(g_tick);
  s.first_step = in.first_step;
  s.last_step = in.last_step;
  s.cluster_count = in.cluster;
  s.count = in.count;
  if (!mapper::scan_header_valid(s)) {
    ++g_in.scans_unusable;
    return;  // the buffer is not committed: readers never see it
  }
  s.start_us = gps_lrf_mon.to_local_us(in.start_time_us);
  s.seq = ++g_scan_seq;
  for (uint16_t i = 0; i < in.count; ++i) s.range_mm[i] = in.range_mm[i];
  rt_scan.commit(g_tick);
}

// ── the node's own steps ──────────────────────────────────────────────────────
void read_encoders(void*, uint32_t) {
  dr::EncoderCounts counts;
  g_encoders_fresh = g_board.read_encoders != nullptr && g_board.read_encoders(g_board.context, counts);
  if (g_encoders_fresh) {
    dead_reck.set_encoders(counts);
  } else {
    ++g_in.encoders_stale;
  }
}

void fan_out_pose(void*, uint32_t tick) {
  const dr::Pose& p = dead_reck.pose();
  ph::Pose h;
  h.t_us = p.tick * kTickUs;
  h.x_m = static_cast<float>(p.x_m);
  h.y_m = static_cast<float>(p.y_m);
  h.heading_rad = static_cast<float>(p.heading_rad);
  h.speed_mps = static_cast<float>(p.speed_mps);
  guidance::Pose g;
  g.p_nf_m = Eigen::Vector2d(p.x_m, p.y_m);
  g.heading_rad = p.heading_rad;
  g.speed_mps = p.speed_mps;
  g.stamp_tick = p.tick;
  // Without fresh counts the pose is a guess: nothing may steer by it.
  g.valid = (p.flags & dr::kEncodersValid) != 0 && g_encoders_fresh;
  if (g.valid) rt_pose_history.write(tick, h);
  rt_pose_nav.write(tick, g);
  rt_pose_control.write(tick, g);
  rt_pose_telemetry.write(tick, p);
}

class BoardPwm final : public pwm::PwmSink {
 public:
  void set_duty(const pwm::PwmDuty& duty) override {
    if (g_board.write_pwm != nullptr) g_board.write_pwm(g_board.context, duty);
  }
};
BoardPwm g_pwm_sink;

void fan_out_control(void*, uint32_t tick) {
  const controller::WheelCommand& w = tank.wheels();
  ControlReport r;
  r.left_radps = static_cast<float>(w.left_radps);
  r.right_radps = static_cast<float>(w.right_radps);
  r.enable = w.enable;
  r.causes = tank.causes();
  rt_control_report.write(tick, r);
}

uint8_t guidance_mode(guidance::FollowerState s) {
  switch (s) {
    case guidance::FollowerState::Pursue: return 0;
    case guidance::FollowerState::Skirt: return 1;
    case guidance::FollowerState::Escape: return 2;
    default: return 3;
  }
}

void fan_out_nav(void*, uint32_t tick) {
  controller::SensorStamps stamps;
  if (g_use_prefed) {
    // A map given in advance does not age.
    stamps.scan_seen = true;
    stamps.scan_tick = tick;
  } else {
    stamps.scan_seen = mapper_m.stats().scans_mapped != 0;
    stamps.scan_tick = tick_of_local_us(tick, mapper_m.last_mapped_start_us(), kTickUs);
  }
  rt_stamps.write(tick, stamps);

  NavReport& r = rt_nav_report.begin_write(tick);  // in place: 0.5 KiB
  const guidance::VtStatus& v = vt.status();
  const guidance::GuidanceCommand& c = follower_m.command();
  r.vt_x_m = static_cast<float>(v.p_nf_m.x());
  r.vt_y_m = static_cast<float>(v.p_nf_m.y());
  r.cmd_heading_rad = static_cast<float>(c.heading_rad);
  r.cmd_speed_mps = static_cast<float>(c.speed_mps);
  r.waypoint_index = wps.status().index;
  r.guidance_mode = guidance_mode(follower_m.state());
  r.stop = c.stop;
  r.vt_waiting = v.waiting;
  r.track_count = 0;
  const mapper::TrackTable& tracks = mapper_m.tracks();
  for (uint8_t i = 0; i < tracks.size() && r.track_count < kReportTracks; ++i) {
    const mapper::Track& t = tracks.track(i);
    if (!t.confirmed) continue;
    TrackSummary& s = r.tracks[r.track_count++];
    s.x_m = t.x_m;
    s.y_m = t.y_m;
    s.r_m = t.r_m;
    s.id = t.id;
    s.hits = static_cast<uint8_t>(t.hits > 255 ? 255 : t.hits);
  }
  rt_nav_report.commit(tick);
}

// ── status ────────────────────────────────────────────────────────────────────
NodeCounters node_counters(void*) {
  NodeCounters c;
  c.input_errors = scan_rx.scans_dropped() + g_in.scans_unusable + g_in.compass_malformed +
                   can_rx_m.frames_malformed();
  c.can_tx_dropped = can_tx.frames_dropped();
  c.can_rx_lost = g_rx.overflows();
  c.slot_overruns = g_scheduler.total_overruns();
  return c;
}

uint8_t node_mode(void*) {
  // Degraded while a sensor node is silent or the controller holds the vehicle
  // for stale data.
  if (can_tx.state() == can::TxState::Stalled) return 2;
  if (!compass_mon.alive() || !gps_lrf_mon.alive() || !g_encoders_fresh) return 2;
  if (tank.state() == controller::TankControllerState::Safe) return 2;
  return 1;
}

template <class T, class... Args>
void rebuild(T& object, Args&&... args) {
  object.~T();
  new (&object) T(static_cast<Args&&>(args)...);
}

}  // namespace

void start(uint32_t first_tick, can::CanPort port, const Board& board, const Config& config) {
  g_port = port;
  g_board = board;
  g_use_prefed = config.use_prefed;
  g_tick = first_tick;
  g_scan_seq = 0;
  g_encoders_fresh = false;
  g_prepared = false;
  g_in = InputCounters{};
  new (&g_rx) rt::Ring<can::CanFrame, kCanRxRing>();

  rebuild(can_rx_m, "master_can_rx");
  rebuild(compass_mon, "compass_monitor");
  rebuild(gps_lrf_mon, "gps_lrf_monitor");
  GpsInputConfig gps = config.gps;
  gps.tick_us = kTickUs;
  rebuild(gps_in, gps, gps_lrf_mon, "gps_input");
  rebuild(scan_rx, "master_scan_rx");
  rebuild(can_tx, g_queue, can::CanPort{nullptr, &forward}, "master_can_tx");
  rebuild(encoder_step, &read_encoders, nullptr, "encoders");
  rebuild(dead_reck, config.dead_reckoning, "dead_reckoning");
  rebuild(aiding, dead_reck, config.gps_aiding, "gps_aiding");
  rebuild(pose_step, &fan_out_pose, nullptr, "pose_fan_out");
  history.clear();
  rebuild(recorder, history, 5, "pose_recorder");
  rebuild(tank, config.controller, "tank_controller");
  rebuild(pwm_m, config.pwm, "pwm_out");
  rebuild(control_step, &fan_out_control, nullptr, "control_fan_out");
  rebuild(mapper_m, history, config.mapper, "mapper");
  rebuild(wps, config.waypoints, "waypoints");
  rebuild(vt, config.virtual_target, "virtual_target");
  rebuild(follower_m, config.follower, "follower");
  rebuild(nav_step, &fan_out_nav, nullptr, "nav_fan_out");
  rebuild(beat, &can_tx, can::id::master_heartbeat, can::id::master_status, "master_beat");
  rebuild(telemetry_m, "telemetry");

  rebuild(rt_compass, kSlots[kCanRxSlot], kSlots[kDrSlot]);
  rebuild(rt_gps, kSlots[kCanRxSlot], kSlots[kDrSlot]);
  rebuild(rt_scan, kSlots[kCanRxSlot], kSlots[kNavSlot]);
  rebuild(rt_pose_history, kSlots[kDrSlot], kSlots[kDrSlot]);
  rebuild(rt_pose_nav, kSlots[kDrSlot], kSlots[kNavSlot]);
  rebuild(rt_pose_control, kSlots[kDrSlot], kSlots[kControlSlot]);
  rebuild(rt_pose_telemetry, kSlots[kDrSlot], kSlots[kTelemetrySlot]);
  rebuild(rt_command, kSlots[kNavSlot], kSlots[kControlSlot]);
  rebuild(rt_stamps, kSlots[kNavSlot], kSlots[kControlSlot]);
  rebuild(rt_nav_report, kSlots[kNavSlot], kSlots[kTelemetrySlot]);
  rebuild(rt_control_report, kSlots[kControlSlot], kSlots[kTelemetrySlot]);

  // Receive side: the kernel/hardware filters and the handlers.
  can_rx_m.set_inbox(&g_rx, kCanRxBudget);
  can_rx_m.add_filter(can::id::master_heartbeat, 0x7FC);  // 0x010…0x013: the heartbeats
  can_rx_m.add_filter(can::id::compass_heading, can::CanRx::kExactId);
  can_rx_m.add_filter(can::id::gps_position, 0x7FC);      // 0x200…0x203
  can_rx_m.add_filter(can::id::scan_begin, 0x7FC);        // 0x300…0x303
  can_rx_m.add_handler(can::id::compass_heartbeat, can::CanRx::kExactId, &can::NodeMonitor::on_frame, &compass_mon);
  can_rx_m.add_handler(can::id::gps_lrf_heartbeat, can::CanRx::kExactId, &can::NodeMonitor::on_frame, &gps_lrf_mon);
  can_rx_m.add_handler(can::id::compass_heading, can::CanRx::kExactId, &on_compass, nullptr);
  can_rx_m.add_handler(can::id::gps_position, 0x7FC, &GpsInput::handler, &gps_in);
  scan_rx.attach(can_rx_m);
  scan_rx.set_sink(&on_scan, nullptr);
  gps_in.connect(&rt_gps);

  dead_reck.set_pose(config.start_x_m, config.start_y_m, config.start_heading_rad);
  dead_reck.connect(dr::DeadReckoning::Ports{nullptr, &rt_compass, nullptr});
  aiding.connect(&rt_gps);
  recorder.connect(&rt_pose_history);

  tank.connect(&rt_command, &rt_pose_control, &rt_stamps);
  pwm_m.connect(&tank.wheels(), &g_pwm_sink);

  if (config.use_prefed) {
    Eigen::Vector2d centres[kMaxPrefed];
    double radii[kMaxPrefed];
    const uint8_t n = config.prefed_count < kMaxPrefed ? config.prefed_count : kMaxPrefed;
    for (uint8_t i = 0; i < n; ++i) {
      centres[i] = Eigen::Vector2d(config.prefed[i].x_m, config.prefed[i].y_m);
      radii[i] = config.prefed[i].radius_m;
    }
    mapper_m.fix_map(centres, radii, n);
  }
  mapper_m.connect(&rt_scan);
  wps.connect(&rt_pose_nav);
  wps.load(config.mission, config.mission_count);
  vt.connect(&wps.status(), &rt_pose_nav, &mapper_m.ptem());
  follower_m.connect(&rt_pose_nav, &wps.status(), &vt.status(), &mapper_m.ptem(), &rt_command);

  beat.configure(first_tick, 10, NodeBeat::Hooks{nullptr, &node_counters, &node_mode});
  telemetry_m.connect(Telemetry::Ports{&rt_pose_telemetry, &rt_nav_report, &rt_control_report, &g_scheduler,
                                       &can_tx, kTickUs});
  g_scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) {
  g_tick = tick;
  // Before the first tick's slots, outside them: the work a node does once
  // when it boots (not at start(), whose caller's stack holds the Config).
  if (!g_prepared) {
    g_prepared = true;
    gps_in.prepare();
  }
  g_scheduler.run_tick(tick, now_tick);
}

rt::Ring<can::CanFrame, kCanRxRing>& can_rx() { return g_rx; }
rt::SchedulerCore& scheduler() { return g_scheduler; }
const dr::DeadReckoning& dead_reckoning() { return dead_reck; }
const dr::GpsAiding& gps_aiding() { return aiding; }
const GpsInput& gps_input() { return gps_in; }
const mapper::Mapper& mapper() { return mapper_m; }
const guidance::ThreatField& threat_field() { return mapper_m.ptem(); }
const guidance::Waypoints& waypoints() { return wps; }
const guidance::VirtualTarget& virtual_target() { return vt; }
const guidance::Follower& follower() { return follower_m; }
const controller::TankController& controller() { return tank; }
const pwm::PwmOut& pwm_out() { return pwm_m; }
const can::NodeMonitor& compass_monitor() { return compass_mon; }
const can::NodeMonitor& gps_lrf_monitor() { return gps_lrf_mon; }

Counters counters() {
  Counters c;
  c.compass_samples = g_in.compass_samples;
  c.compass_no_clock = g_in.compass_no_clock;
  c.encoders_stale = g_in.encoders_stale;
  c.gps_fixes = gps_in.counters().fixes;
  c.scans_received = g_in.scans_received;
  c.scans_dropped = scan_rx.scans_dropped();
  c.scans_unusable = g_in.scans_unusable;
  c.scans_mapped = mapper_m.stats().scans_mapped;
  c.can_rx_overflows = g_rx.overflows();
  c.can_sent = can_tx.frames_sent();
  c.can_dropped = can_tx.frames_dropped();
  c.slot_overruns = g_scheduler.total_overruns();
  c.telemetry_reports = telemetry_m.reports();
  return c;
}

void format_status(rt::Text& out) {
  const Counters c = counters();
  out.put("master node: compass samples ").num(c.compass_samples).put(" (before its clock ").num(c.compass_no_clock)
      .put("), encoder releases stale ").num(c.encoders_stale).put(", gps fixes ").num(c.gps_fixes).put(", scans received ").num(c.scans_received)
      .put(" dropped ").num(c.scans_dropped).put(" unusable ").num(c.scans_unusable).put(" mapped ")
      .num(c.scans_mapped).put(", tracks ").num(mapper_m.tracks().confirmed_count())
      .put(", waypoint ").num(wps.status().index).put('/').num(wps.status().count)
      .put(", follower ").put(follower_m.state_name()).put(", controller ").put(tank.state_name())
      .put(", can rx overflows ").num(c.can_rx_overflows).put(", can sent ").num(c.can_sent)
      .put(" dropped ").num(c.can_dropped).put(", slot overruns ").num(c.slot_overruns).put('\n');
}

}  // namespace ugv::nodes::master
