// The three nodes linked into the simulation's process: the loop's callbacks are
// their boards.
#include "hostsim/sim/node_set.hpp"

#include <optional>

#include "boards/host/plant_link.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"

namespace ugv::hostsim::sim {
namespace {

namespace master = ugv::nodes::master;
namespace compass = ugv::nodes::compass;
namespace gps_lrf = ugv::nodes::gps_lrf;

// The nodes' C-style callbacks reach the setup through this.
const NodeSetup* g_setup = nullptr;

template <class Ring>
uint64_t push_bytes(Ring& ring, const std::vector<uint8_t>& bytes) {
  return bytes.size() - ring.push_run(bytes.data(), bytes.size());
}

std::vector<TrackView> track_views() {
  std::vector<TrackView> out;
  const mapper::TrackTable& t = master::mapper().tracks();
  for (uint8_t i = 0; i < t.size(); ++i) {
    const mapper::Track& k = t.track(i);
    out.push_back({k.x_m, k.y_m, k.r_m, k.hits, k.confirmed});
  }
  return out;
}

void add_slots(std::vector<SlotFigures>& out, const char* node, const rt::SchedulerCore& sch) {
  for (uint8_t i = 0; i < sch.slot_count(); ++i) {
    const rt::SlotStats& st = sch.stats(i);
    out.push_back({node, sch.slot(i).name, sch.slot(i).period_ticks, st.runs, st.min_us, st.max_us, st.total_us,
                   st.overruns, st.slips});
  }
}

class HostNodeSet final : public NodeSet {
 public:
  ~HostNodeSet() override {
    rt::install_ticklog(nullptr);
    g_setup = nullptr;
  }

  void start(const NodeSetup& setup) override {
    setup_ = setup;
    g_setup = &setup_;
    rt::install_ticklog(setup_.compass_log);
    compass::start(setup_.compass_first_tick, setup_.bus->port(setup_.compass_node), setup_.compass);
    gps_lrf::Config gc;
    gc.lrf_bitrate = scip::BitrateSink{nullptr, [](void*, uint32_t bitrate) { g_setup->lrf_bitrate(bitrate); }};
    rt::install_ticklog(setup_.gps_lrf_log);
    gps_lrf::start(setup_.gps_lrf_first_tick, setup_.bus->port(setup_.gps_lrf_node), gc);
    rt::install_ticklog(setup_.master_log);
    master::Board board{nullptr,
                        [](void*, msg::EncoderCounts& c) {
                          c = g_setup->read_encoders();
                          return true;
                        },
                        [](void*, const msg::PwmDuty& d) { g_setup->write_pwm(d); }};
    drive_link_.reset();
    if (setup_.drive_frames) {
      drive_link_.emplace(setup_.bus->port(setup_.master_node));
      drive_link_->set_tick(setup_.master_first_tick);
      board = master::Board{&*drive_link_, &boards::host::PlantLink::read_encoders_fn,
                            &boards::host::PlantLink::write_pwm_fn};
    }
    master::start(setup_.master_first_tick, setup_.bus->port(setup_.master_node), board, setup_.master);
  }

  uint64_t compass_rx(const std::vector<uint8_t>& bytes) override { return push_bytes(compass::uart_rx(), bytes); }
  uint64_t gps_rx(const std::vector<uint8_t>& bytes) override { return push_bytes(gps_lrf::gps_rx(), bytes); }
  uint64_t lrf_rx(const std::vector<uint8_t>& bytes) override { return push_bytes(gps_lrf::lrf_rx(), bytes); }
  void bus_tick(uint64_t k) override {
    if (drive_link_) drive_link_->set_tick(setup_.master_first_tick + static_cast<uint32_t>(k));
  }
  void master_can_rx(const can::CanFrame& frame) override {
    if (drive_link_ && drive_link_->take(frame)) return;
    master::can_rx().push(frame);
  }

  void run_tick(uint64_t k, bool, bool points, std::string& lrf_commands,
                std::vector<std::pair<float, float>>& laser_hits) override {
    rt::install_ticklog(setup_.compass_log);
    const uint32_t ct = setup_.compass_first_tick + static_cast<uint32_t>(k);
    compass::run_tick(ct, ct);
    rt::install_ticklog(setup_.gps_lrf_log);
    const uint32_t gt = setup_.gps_lrf_first_tick + static_cast<uint32_t>(k);
    gps_lrf::run_tick(gt, gt);
    uint8_t b;
    while (gps_lrf::lrf_tx().pop(b)) lrf_commands.push_back(static_cast<char>(b));
    rt::install_ticklog(setup_.master_log);
    const uint32_t mt = setup_.master_first_tick + static_cast<uint32_t>(k);
    master::run_tick(mt, mt);
    if (drive_link_) drive_link_->flush();
    if (points && master::mapper().stats().scans_mapped != mapped_seen_) {
      mapped_seen_ = master::mapper().stats().scans_mapped;
      const mapper::ScanPoints& pts = master::mapper().last_points();
      for (uint16_t i = 0; i < pts.count; ++i) {
        if (pts.is_valid(i)) laser_hits.emplace_back(pts.x_m(i), pts.y_m(i));
      }
    }
  }

  MasterTick master_tick() const override {
    MasterTick m;
    m.waypoint_index = master::waypoints().status().index;
    m.waypoints_done = master::waypoints().state() == guidance::WaypointsState::Done;
    m.controller_stopped = master::controller().state() == controller::TankControllerState::Stopped;
    m.scans_mapped = master::mapper().stats().scans_mapped;
    return m;
  }

  MasterProbe probe() const override {
    MasterProbe p;
    const msg::Pose& est = master::dead_reckoning().pose();
    p.est_x_m = est.x_m;
    p.est_y_m = est.y_m;
    p.est_heading_rad = est.heading_rad;
    p.vt_x_m = master::virtual_target().position().x();
    p.vt_y_m = master::virtual_target().position().y();
    p.cmd_heading_rad = master::follower().command().heading_rad;
    p.cmd_speed_mps = master::follower().command().speed_mps;
    p.follower_state = static_cast<int>(master::follower().state());
    p.tracks = track_views();
    return p;
  }

  NodeFinal finish() override {
    NodeFinal f;
    add_slots(f.slots, "compass", compass::scheduler());
    add_slots(f.slots, "gps_lrf", gps_lrf::scheduler());
    add_slots(f.slots, "master", master::scheduler());
    f.master = master::counters();
    f.follower_traps = master::follower().traps();
    f.follower_side_switches = master::follower().side_switches();
    f.follower_state = master::follower().state_name();
    f.tracks = track_views();
    const guidance::ThreatField& field = master::threat_field();
    f.threat = [&field](double x, double y) { return field.value(Eigen::Vector2d(x, y)); };
    f.restricted_level = field.restricted_level();
    const gps_lrf::Counters g = gps_lrf::counters();
    f.gps_lrf_scans_sent = g.scans_sent;
    f.gps_lrf_scans_refused = g.scans_refused;
    f.gps_lrf_nmea_rejected = g.nmea_rejected;
    f.gps_lrf_scip_errors = g.scip_errors;
    f.gps_lrf_can_dropped = g.can_dropped;
    char buf[512];
    rt::Text out(buf, sizeof buf);
    master::format_status(out);
    f.master_status = out.c_str();
    rt::Text out2(buf, sizeof buf);
    compass::format_status(out2);
    f.compass_status = out2.c_str();
    rt::Text out3(buf, sizeof buf);
    gps_lrf::format_status(out3);
    f.gps_lrf_status = out3.c_str();
    if (drive_link_) {
      f.drive_encoder_frames_lost = drive_link_->counters().encoder_lost;
      f.drive_pwm_frames_sent = drive_link_->counters().pwm_sent;
    }
    return f;
  }

 private:
  NodeSetup setup_;
  std::optional<boards::host::PlantLink> drive_link_;
  uint32_t mapped_seen_ = 0;
};

}  // namespace

std::unique_ptr<NodeSet> host_node_set() { return std::make_unique<HostNodeSet>(); }

}  // namespace ugv::hostsim::sim
