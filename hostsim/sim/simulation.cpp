#include "hostsim/sim/simulation.hpp"

#include <chrono>
#include <cstdint>
#include <cmath>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>

#include "boards/host/host_board.hpp"
#include "boards/sim/lockstep.hpp"
#include "hostsim/bus/can_bus.hpp"
#include "hostsim/bus/candump.hpp"
#include "hostsim/report/contour.hpp"
#include "hostsim/scenario/scenario_world.hpp"
#include "hostsim/sensors/uart.hpp"
#include "hostsim/sim/can_log_file.hpp"
#include "hostsim/sim/master_config.hpp"
#include "hostsim/sim/node_set.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/codec.hpp"
#include "nodes/compass/compass_node.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"
#include "nodes/master/master_node.hpp"
#include "runtime/ticklog.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::sim {
namespace {

namespace master = ugv::nodes::master;
namespace compass = ugv::nodes::compass;
namespace gps_lrf = ugv::nodes::gps_lrf;

constexpr int64_t kTickNs = 1'000'000;
// The nodes boot at different instants: their tick counters (and clocks) differ
// by these at simulation time 0. The gps_lrf node's clock wraps during a run.
constexpr uint32_t kMasterFirstTick = 1;
constexpr uint32_t kCompassFirstTick = 7'919;
constexpr uint32_t kGpsLrfFirstTick = 4'294'667u;  // its µs clock wraps 300 s into the run

// The pieces of the loop that the nodes' boards reach.
struct Loop {
  scenario::ScenarioWorld* world = nullptr;
  sensors::UartTx* lrf_command_line = nullptr;
  uint32_t lrf_uart_baud = 115200;
  uint64_t lrf_framing_errors = 0;
  uint64_t command_framing_errors = 0;
};
Loop g_loop;

void set_lrf_bitrate(uint32_t bitrate) {
  g_loop.lrf_uart_baud = bitrate;
  g_loop.lrf_command_line->set_baud(bitrate);
}

msg::EncoderCounts read_encoders() {
  msg::EncoderCounts c;
  c.left = g_loop.world->world.tank().encoder_left();
  c.right = g_loop.world->world.tank().encoder_right();
  return c;
}

// The nodes' tick logs, once per process (the nodes are single instances
// too): 2.4 MB of static storage, of which a mission writes some 250 kB. Pages
// are faulted in only as records are written (~12 us each on a virtual
// machine; clearing the whole of it was 7 ms, and huge pages for it stalled
// the start of a run for up to 8 ms while the kernel compacted memory).
struct TickLogs {
  rt::TickLog<65536> master, compass, gps_lrf;
};

TickLogs& tick_logs() {
  static TickLogs logs;
  return logs;
}

// The plant node of drive_frames: duties from plant_pwm, a watchdog for a
// silent master (as hostsim/plant has it).
struct DrivePlant {
  world::PwmDuties duties{};
  int64_t last_pwm_ns = -1;
  uint8_t encoder_seq = 0;
  bool encoder_pending = false;
  can::CanFrame encoder_frame{};
  uint64_t pwm_frames = 0;
};
constexpr int64_t kPwmTimeoutNs = 100'000'000;


void write_pwm(const msg::PwmDuty& d) {
  world::PwmDuties w;
  w.right_forward = d.duty[msg::kRightForward];
  w.right_back = d.duty[msg::kRightBack];
  w.left_forward = d.duty[msg::kLeftForward];
  w.left_back = d.duty[msg::kLeftBack];
  g_loop.world->world.set_duties(w);
}

}  // namespace


namespace {

void append(void* context, const uint8_t* data, size_t size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  out->insert(out->end(), data, data + size);
}

// The nearest confirmed track to (x, y) within 1 m, or null.
const TrackView* nearest_track(const std::vector<TrackView>& tracks, double x, double y) {
  const TrackView* best = nullptr;
  double best_d = 1.0;
  for (const TrackView& t : tracks) {
    const double d = std::hypot(t.x_m - x, t.y_m - y);
    if (t.confirmed && d < best_d) {
      best_d = d;
      best = &t;
    }
  }
  return best;
}

// A point in the body frame of a pose (x forward, y right).
std::pair<double, double> in_body(double px, double py, double x, double y, double heading) {
  const double dx = px - x, dy = py - y, c = std::cos(heading), s = std::sin(heading);
  return {c * dx + s * dy, -s * dx + c * dy};
}

double heading_of(double rad) { return std::remainder(rad, msg::kTwoPi); }

}  // namespace

SimResult run(const scenario::Scenario& scenario_in, const SimOptions& options) {
  const std::unique_ptr<NodeSet> nodes = host_node_set();
  return run(scenario_in, options, *nodes);
}

SimResult run(const scenario::Scenario& scenario_in, const SimOptions& options, NodeSet& nodes) {
  scenario::Scenario s = scenario_in;
  if (options.seed) s.seed = *options.seed;
  if (options.time_limit_s) s.time_limit_s = *options.time_limit_s;
  const auto wall_start = std::chrono::steady_clock::now();

  SimResult result;
  result.scenario = s.name;
  if (s.vehicle_replaced) result.vehicle = s.vehicle.file;
  result.seed = s.seed;
  result.waypoint_count = static_cast<int>(s.mission.waypoints.size());
  result.proximity_m = s.mission.proximity_m;
  WaypointJudge judge(s.mission.waypoints, s.mission.proximity_m);

  // Slot times: host measurements (they vary from run to run; nothing else
  // does), or the lockstep clock, which makes every output reproducible.
  boards::sim::Lockstep virtual_clock(msg::kTickUs);
  if (options.slot_clock == SimOptions::SlotClock::Host) {
    boards::host::install_clock();
  } else {
    virtual_clock.install();
  }
  scenario::ScenarioWorld w(s);
  sensors::UartTx lrf_command_line(s.lrf.baud);
  g_loop = Loop{};
  g_loop.world = &w;
  g_loop.lrf_command_line = &lrf_command_line;
  g_loop.lrf_uart_baud = s.lrf.baud;

  bus::BusParams bp;
  bus::CanBus can_bus(bp);
  const int master_node = can_bus.attach("master", [&nodes](const can::CanFrame& f, int64_t t_ns) {
    can::CanFrame rx = f;
    // The master's clock: its tick count times 1 ms, from its boot.
    rx.time_us = static_cast<uint32_t>((t_ns / 1000) + int64_t{kMasterFirstTick} * msg::kTickUs);
    nodes.master_can_rx(rx);
  });
  const int compass_node = can_bus.attach("compass", [](const can::CanFrame&, int64_t) {});
  const int gps_lrf_node = can_bus.attach("gps_lrf", [](const can::CanFrame&, int64_t) {});
  DrivePlant drive_plant;
  int plant_node = -1;
  if (options.drive_frames) {
    plant_node = can_bus.attach("plant", [&drive_plant](const can::CanFrame& f, int64_t t_ns) {
      can::PlantPwm pwm;
      if (!can::decode(f, pwm).frame_ok()) return;
      drive_plant.duties.right_forward = pwm.right_forward;
      drive_plant.duties.right_back = pwm.right_back;
      drive_plant.duties.left_forward = pwm.left_forward;
      drive_plant.duties.left_back = pwm.left_back;
      drive_plant.last_pwm_ns = t_ns;
      ++drive_plant.pwm_frames;
    });
  }
  // can.log goes to its file as the frames end, formatted and written by a
  // thread of its own.
  std::unique_ptr<CanLogFile> can_log_file;
  if (!options.can_log_file.empty()) {
    can_log_file = std::make_unique<CanLogFile>(options.can_log_file);
    result.can_log_file = options.can_log_file;
  }
  if (options.keep_can_log || can_log_file) {
    can_bus.set_observer([&result, &options, &can_log_file](const bus::Delivered& d) {
      if (options.keep_can_log) result.can_log.push_back({d.end_ns, d.frame});
      if (can_log_file) can_log_file->add(d.end_ns, d.frame);
    });
  }

  // One tick log per node: the runtime traces into whichever is installed.
  TickLogs& logs = tick_logs();
  rt::TickLog<65536>& master_log = logs.master;
  rt::TickLog<65536>& compass_log = logs.compass;
  rt::TickLog<65536>& gps_lrf_log = logs.gps_lrf;
  master_log.clear();
  compass_log.clear();
  gps_lrf_log.clear();

  NodeSetup setup;
  setup.compass.variation_deg = s.compass.variation_deg;
  setup.master = master_config(s);
  setup.compass_first_tick = kCompassFirstTick;
  setup.gps_lrf_first_tick = kGpsLrfFirstTick;
  setup.master_first_tick = kMasterFirstTick;
  setup.bus = &can_bus;
  setup.compass_node = compass_node;
  setup.gps_lrf_node = gps_lrf_node;
  setup.master_node = master_node;
  setup.lrf_bitrate = &set_lrf_bitrate;
  setup.read_encoders = &read_encoders;
  setup.write_pwm = &write_pwm;
  setup.drive_frames = options.drive_frames;
  setup.compass_log = &compass_log;
  setup.gps_lrf_log = &gps_lrf_log;
  setup.master_log = &master_log;
  nodes.start(setup);

  const uint64_t limit_ticks = static_cast<uint64_t>(std::llround(s.time_limit_s * 1000.0));
  const uint64_t sample_every = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(options.sample_period_s * 1000.0)));
  // Room for every sample up front: growing would copy them (and fault fresh pages) as it goes.
  result.samples.reserve(static_cast<size_t>(std::min<uint64_t>(limit_ticks / sample_every + 1, 1u << 20)));
  std::vector<uint8_t> bytes;
  std::vector<uint8_t> lrf_bytes;
  std::string cmd, got;
  uint64_t lrf_lost = 0, gps_lost = 0, compass_lost = 0;
  int last_index = 0;
  bool done = false;
  double prev_x = s.start.x_m, prev_y = s.start.y_m;
  std::vector<ObstacleResult> relative(s.obstacles.cylinders.size());
  uint64_t k = 0;
  for (; k < limit_ticks && !done; ++k) {
    const int64_t t = static_cast<int64_t>(k) * kTickNs;
    // 1. sensor lines
    bytes.clear();
    w.compass.poll(t, bytes);
    compass_lost += nodes.compass_rx(bytes);
    bytes.clear();
    w.gps.poll(t, bytes);
    gps_lost += nodes.gps_rx(bytes);
    lrf_bytes.clear();
    g_loop.lrf_framing_errors += w.lrf.poll_at(t, g_loop.lrf_uart_baud, lrf_bytes);
    lrf_lost += nodes.lrf_rx(lrf_bytes);
    // 2. the bus
    nodes.bus_tick(k);
    can_bus.advance_to(t);
    // 3. the nodes
    const bool sample_now = k % sample_every == 0;
    cmd.clear();
    nodes.run_tick(k, sample_now, options.keep_laser_hits, cmd, result.laser_hits);
    {
      // The node's commands leave at its UART's rate.
      if (!cmd.empty()) lrf_command_line.send(cmd, t);
      got.clear();
      g_loop.command_framing_errors += lrf_command_line.deliver_at(t + kTickNs, w.lrf.baud(), got);
      if (!got.empty()) w.lrf.receive(got, t + kTickNs);
    }
    // 4. the world
    if (options.drive_frames) {
      const bool fresh = drive_plant.last_pwm_ns >= 0 && t - drive_plant.last_pwm_ns <= kPwmTimeoutNs;
      w.world.set_duties(fresh ? drive_plant.duties : world::PwmDuties{});
    }
    w.world.step();
    if (options.drive_frames) {
      // The plant latches its counters every 10 ms.
      if ((k + 1) % 10 == 0) {
        can::CanFrame& e = drive_plant.encoder_frame;
        e = can::make_frame(can::message(can::id::plant_encoders));
        can::encode(can::PlantEncoders{.left_count = w.world.tank().encoder_left(),
                                       .right_count = w.world.tank().encoder_right(),
                                       .seq = drive_plant.encoder_seq++},
                    e);
        drive_plant.encoder_pending = true;
      }
      const can::CanPort plant_port = can_bus.port(plant_node);
      if (drive_plant.encoder_pending && plant_port.try_send(plant_port.context, drive_plant.encoder_frame)) {
        drive_plant.encoder_pending = false;
      }
    }
    virtual_clock.advance();

    const msg::Pose& p = w.world.tank().pose();
    result.path_length_m += std::hypot(p.x_m - prev_x, p.y_m - prev_y);
    prev_x = p.x_m;
    prev_y = p.y_m;
    const MasterTick mtick = nodes.master_tick();
    const bool finished = mtick.waypoints_done;
    while (last_index < mtick.waypoint_index || (finished && last_index < result.waypoint_count)) {
      const auto& wp = s.mission.waypoints[static_cast<size_t>(last_index)];
      result.waypoints_reached.push_back({last_index, wp.x_m, wp.y_m, (k + 1) * 1e-3});
      ++last_index;
    }
    judge.observe((k + 1) * 1e-3, p.x_m, p.y_m, finished ? result.waypoint_count : mtick.waypoint_index);
    if (sample_now) {
      const MasterProbe probe = nodes.probe();
      Sample sm{};
      sm.t_s = (k + 1) * 1e-3;
      const world::VehicleState vs = w.world.state_at(w.world.time_ns());
      sm.x_m = p.x_m;
      sm.y_m = p.y_m;
      sm.heading_rad = heading_of(p.heading_rad);
      sm.speed_mps = vs.speed_mps;
      sm.est_x_m = probe.est_x_m;
      sm.est_y_m = probe.est_y_m;
      sm.est_heading_rad = probe.est_heading_rad;
      sm.vt_x_m = probe.vt_x_m;
      sm.vt_y_m = probe.vt_y_m;
      sm.cmd_heading_rad = probe.cmd_heading_rad;
      sm.cmd_speed_mps = probe.cmd_speed_mps;
      sm.clearance_m = w.world.clearance_m();
      sm.waypoint_index = mtick.waypoint_index;
      sm.guidance_mode = probe.follower_state;
      result.samples.push_back(sm);
      for (size_t i = 0; i < s.obstacles.cylinders.size(); ++i) {
        const world::Circle& c = s.obstacles.cylinders[i];
        const double range = std::hypot(c.centre_m.x() - p.x_m, c.centre_m.y() - p.y_m);
        const TrackView* t = nearest_track(probe.tracks, c.centre_m.x(), c.centre_m.y());
        if (t == nullptr || range < 0.5 || range > 3.5) continue;
        const auto truth = in_body(c.centre_m.x(), c.centre_m.y(), p.x_m, p.y_m, p.heading_rad);
        const auto mapped = in_body(t->x_m, t->y_m, probe.est_x_m, probe.est_y_m, probe.est_heading_rad);
        const double e = std::hypot(mapped.first - truth.first, mapped.second - truth.second);
        relative[i].relative_error_mean_m += e;
        relative[i].relative_error_max_m = std::max(relative[i].relative_error_max_m, e);
        ++relative[i].relative_samples;
      }
    }
    if (w.world.collided() && !result.collision) {
      result.collision = true;
      result.collision_t_s = (k + 1) * 1e-3;
      done = true;
    }
    if (finished && mtick.controller_stopped &&
        std::abs(w.world.state_at(w.world.time_ns()).speed_mps) < 1e-3) {
      done = true;
    }
    if (options.progress && k % 1000 == 999) options.progress((k + 1) * 1e-3, s.time_limit_s);
  }
  const uint64_t ticks_run = k;
  if (can_log_file) can_log_file->close();
  const auto wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  result.mission_time_s = ticks_run * 1e-3;
  result.wall_s = wall;
  result.sim_speed = wall > 0 ? result.mission_time_s / wall : 0.0;
  result.min_clearance_m = w.world.min_clearance_m();
  result.final_x_m = w.world.tank().pose().x_m;
  result.final_y_m = w.world.tank().pose().y_m;
  double sum_e = 0, sum_h = 0;
  for (const Sample& sm : result.samples) {
    const double e = std::hypot(sm.est_x_m - sm.x_m, sm.est_y_m - sm.y_m);
    const double h = std::abs(std::remainder(sm.est_heading_rad - sm.heading_rad, msg::kTwoPi)) *
                     57.295779513082320876798;
    sum_e += e;
    sum_h += h;
    result.pose_error_max_m = std::max(result.pose_error_max_m, e);
    result.heading_error_max_deg = std::max(result.heading_error_max_deg, h);
  }
  if (!result.samples.empty()) {
    result.pose_error_mean_m = sum_e / result.samples.size();
    result.heading_error_mean_deg = sum_h / result.samples.size();
  }
  const bool all_believed = static_cast<int>(result.waypoints_reached.size()) == result.waypoint_count;
  result.true_waypoints = judge.waypoints();
  result.believed_success = all_believed && !result.collision;
  result.success = judge.all_reached() && !result.collision;
  result.outcome = result.collision ? "collision"
                   : all_believed   ? (judge.all_reached() ? "mission complete" : "waypoint missed")
                                    : "time limit";

  const NodeFinal fin = nodes.finish();
  // Obstacles: the nearest confirmed track to each true cylinder.
  const std::vector<TrackView>& tracks = fin.tracks;
  for (size_t ci = 0; ci < s.obstacles.cylinders.size(); ++ci) {
    const world::Circle& c = s.obstacles.cylinders[ci];
    ObstacleResult o = relative[ci];
    if (o.relative_samples > 0) o.relative_error_mean_m /= o.relative_samples;
    o.x_m = c.centre_m.x();
    o.y_m = c.centre_m.y();
    o.r_m = c.radius_m;
    if (const TrackView* tr = nearest_track(tracks, o.x_m, o.y_m)) {
      o.mapped = true;
      o.mapped_x_m = tr->x_m;
      o.mapped_y_m = tr->y_m;
      o.mapped_r_m = tr->r_m;
      o.centre_error_m = std::hypot(tr->x_m - o.x_m, tr->y_m - o.y_m);
      o.radius_error_m = tr->r_m - c.radius_m;
      o.hits = tr->hits;
    }
    result.obstacles.push_back(o);
  }

  result.bus_load_mean = can_bus.load();
  result.bus_load_peak = can_bus.peak_window_load();
  result.bus_frames = can_bus.frames();
  result.bus_stats = can_bus.format_stats();

  for (const SlotFigures& st : fin.slots) {
    SlotResult r;
    r.node = st.node;
    r.slot = st.slot;
    r.period_ticks = st.period_ticks;
    r.runs = st.runs;
    r.max_us = st.max_us;
    r.mean_us = st.runs == 0 ? 0.0 : static_cast<double>(st.total_us) / st.runs;
    r.overruns = st.overruns;
    r.slips = st.slips;
    result.slots.push_back(r);
  }

  const master::Counters& mc = fin.master;
  struct {
    uint32_t scans_sent, scans_refused, nmea_rejected, scip_errors, can_dropped;
  } gc2{fin.gps_lrf_scans_sent, fin.gps_lrf_scans_refused, fin.gps_lrf_nmea_rejected, fin.gps_lrf_scip_errors,
        fin.gps_lrf_can_dropped};
  result.counters = {
      {"master.scans_received", mc.scans_received},     {"master.scans_dropped", mc.scans_dropped},
      {"master.scans_unusable", mc.scans_unusable},     {"master.scans_mapped", mc.scans_mapped},
      {"master.compass_samples", mc.compass_samples},   {"master.gps_fixes", mc.gps_fixes},
      {"master.can_rx_overflows", mc.can_rx_overflows}, {"master.can_dropped", mc.can_dropped},
      {"gps_lrf.scans_sent", gc2.scans_sent},           {"gps_lrf.scans_refused", gc2.scans_refused},
      {"gps_lrf.nmea_rejected", gc2.nmea_rejected},     {"gps_lrf.scip_errors", gc2.scip_errors},
      {"gps_lrf.can_dropped", gc2.can_dropped},         {"lrf.scans_sent", w.lrf.scans_sent()},
      {"lrf.scans_skipped", w.lrf.scans_skipped()},     {"lrf.framing_errors", g_loop.lrf_framing_errors},
      {"uart.bytes_lost", lrf_lost + gps_lost + compass_lost},
      {"follower.traps", fin.follower_traps},
      {"follower.side_switches", fin.follower_side_switches},
  };
  if (options.drive_frames) {
    result.counters.insert(result.counters.end(),
                           {{"master.encoders_stale", mc.encoders_stale},
                            {"master.encoder_frames_lost", fin.drive_encoder_frames_lost},
                            {"master.pwm_frames_sent", fin.drive_pwm_frames_sent},
                            {"plant.pwm_frames", drive_plant.pwm_frames}});
  }
  result.final_guidance = fin.follower_state;

  if (options.keep_contours) {
    // The restricted areas of the final map (what guidance steered by).
    double x0 = s.start.x_m, x1 = s.start.x_m, y0 = s.start.y_m, y1 = s.start.y_m;
    for (const auto& wp : s.mission.waypoints) {
      x0 = std::min(x0, wp.x_m), x1 = std::max(x1, wp.x_m), y0 = std::min(y0, wp.y_m), y1 = std::max(y1, wp.y_m);
    }
    for (const world::Circle& c : s.obstacles.cylinders) {
      x0 = std::min(x0, c.centre_m.x()), x1 = std::max(x1, c.centre_m.x());
      y0 = std::min(y0, c.centre_m.y()), y1 = std::max(y1, c.centre_m.y());
    }
    const report::Box box{x0 - 2.0, x1 + 2.0, y0 - 2.0, y1 + 2.0};
    // 2 cm cells, coarser on a field so large that they would pass 250 000.
    const double area = (box.x_max - box.x_min) * (box.y_max - box.y_min);
    const double cell = std::max(0.02, std::sqrt(area / 250000.0));
    const auto lines = report::contour_lines(fin.threat, fin.restricted_level, box, cell);
    for (const auto& line : lines) {
      std::vector<std::pair<double, double>> pts;
      pts.reserve(line.size());
      for (const report::Point& q : line) pts.emplace_back(q.x_m, q.y_m);
      result.restricted_contours.push_back(std::move(pts));
    }
  }

  result.master_status = fin.master_status;
  result.compass_status = fin.compass_status;
  result.gps_lrf_status = fin.gps_lrf_status;

  auto serialise = [&result](const char* name, const rt::TickLogBase& log, const rt::SchedulerCore& sch) {
    std::vector<uint8_t> data;
    rt::write_ticklog(log, sch, &append, &data);
    result.ticklogs.emplace_back(name, std::move(data));
  };
  serialise("compass", compass_log, compass::scheduler());
  serialise("gps_lrf", gps_lrf_log, gps_lrf::scheduler());
  serialise("master", master_log, master::scheduler());
  rt::install_ticklog(nullptr);
  return result;
}

}  // namespace ugv::hostsim::sim
