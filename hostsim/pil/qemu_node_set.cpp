#include "hostsim/pil/qemu_node_set.hpp"

#include <future>
#include <stdexcept>

#include "boards/pil/master_params.hpp"
#include "boards/pil/pil_params.hpp"
#include "machines/guidance/follower.hpp"
#include "machines/ptem/ptem.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"

namespace ugv::hostsim::pil {
namespace link = boards::pil;
namespace master = nodes::master;
namespace compass = nodes::compass;
namespace gps_lrf = nodes::gps_lrf;

namespace {

constexpr double kTargetCpuHz = 25e6;
constexpr double kInstructionsPerTargetUs = kTargetCpuHz / 1e6;

can::CanFrame read_can(link::Reader& r) {
  can::CanFrame f;
  f.id = r.u16();
  f.dlc = r.u8();
  for (uint8_t i = 0; i < f.dlc && i < can::kMaxDlc; ++i) f.data[i] = r.u8();
  return f;
}

sim::TrackView read_track(link::Reader& r) {
  sim::TrackView t;
  t.x_m = r.f32();
  t.y_m = r.f32();
  t.r_m = r.f32();
  t.hits = r.u16();
  t.confirmed = r.u8() != 0;
  return t;
}

}  // namespace

QemuNodeSet::QemuNodeSet(const PilOptions& options) : options_(options) {
  // The three QEMUs start in parallel (each takes a moment to come up).
  auto make = [this](const char* name, const char* elf) {
    QemuOptions q = options_.qemu;
    if (!q.console_log.empty()) q.console_log += std::string(".") + name;
    return std::make_unique<QemuNode>(name, options_.image_dir / elf, q);
  };
  auto c = std::async(std::launch::async, make, "compass", "compass_node_pil.elf");
  auto g = std::async(std::launch::async, make, "gps_lrf", "gps_lrf_node_pil.elf");
  auto m = std::async(std::launch::async, make, "master", "master_node_pil.elf");
  compass_ = c.get();
  gps_lrf_ = g.get();
  master_ = m.get();
}

QemuNodeSet::~QemuNodeSet() = default;

void QemuNodeSet::start(const sim::NodeSetup& setup) {
  if (setup.drive_frames) {
    throw std::runtime_error("processor in the loop: the master's encoders and duties cross the PIL link, not drive frames");
  }
  setup_ = setup;
  // The node code linked here is started too, never ticked: its schedulers are
  // the dictionary (slot, machine and state names) of the targets' tick logs.
  rt::install_ticklog(nullptr);
  const can::CanPort refuse{nullptr, [](void*, const can::CanFrame&) { return false; }};
  compass::start(setup.compass_first_tick, refuse, setup.compass);
  gps_lrf::start(setup.gps_lrf_first_tick, refuse, gps_lrf::Config{});
  master::start(setup.master_first_tick, refuse,
                master::Board{nullptr, [](void*, msg::EncoderCounts&) { return false; },
                              [](void*, const msg::PwmDuty&) {}},
                setup.master);

  link::Writer cv(link::ToNode::Param);
  cv.u8(static_cast<uint8_t>(link::CompassParam::VariationDeg)).u8(0).f64(setup.compass.variation_deg);
  compass_->send(cv);
  master::Config mc = setup.master;
  for (uint8_t id = 1; id < static_cast<uint8_t>(link::MasterParam::End); ++id) {
    const auto p = static_cast<link::MasterParam>(id);
    for (uint8_t i = 0; i < link::master_param_indices(mc, p); ++i) {
      link::Writer w(link::ToNode::Param);
      w.u8(id).u8(i).f64(link::get_master_param(mc, p, i));
      master_->send(w);
    }
  }
  struct {
    QemuNode* node;
    uint32_t first;
    rt::TickLogBase* log;
  } starts[] = {{compass_.get(), setup.compass_first_tick, setup.compass_log},
                {gps_lrf_.get(), setup.gps_lrf_first_tick, setup.gps_lrf_log},
                {master_.get(), setup.master_first_tick, setup.master_log}};
  for (auto& s : starts) {
    link::Writer w(link::ToNode::Start);
    w.u32(s.first);
    s.node->send(w);
    s.node->flush();
  }
  for (auto& s : starts) {
    for (const Frame& f : s.node->collect_until(link::ToHost::Started)) {
      handle_common(f, -1, s.log);
      if (f.is(link::ToHost::Baud)) {
        link::Reader r = f.reader();
        r.u8();
        setup_.lrf_bitrate(r.u32());
      }
    }
  }
}

void QemuNodeSet::bytes_to(QemuNode& node, uint8_t port, const std::vector<uint8_t>& bytes) {
  size_t off = 0;
  while (off < bytes.size()) {
    const size_t n = std::min(bytes.size() - off, link::kMaxPayload - 1);
    link::Writer w(link::ToNode::Bytes);
    w.u8(port).bytes(bytes.data() + off, n);
    node.send(w);
    off += n;
  }
}

// What the node's ring refuses it counts itself (the node's overflow counters).
uint64_t QemuNodeSet::compass_rx(const std::vector<uint8_t>& bytes) {
  bytes_to(*compass_, static_cast<uint8_t>(link::Port::Compass), bytes);
  return 0;
}
uint64_t QemuNodeSet::gps_rx(const std::vector<uint8_t>& bytes) {
  bytes_to(*gps_lrf_, static_cast<uint8_t>(link::Port::Gps), bytes);
  return 0;
}
uint64_t QemuNodeSet::lrf_rx(const std::vector<uint8_t>& bytes) {
  bytes_to(*gps_lrf_, static_cast<uint8_t>(link::Port::Lrf), bytes);
  return 0;
}

void QemuNodeSet::master_can_rx(const can::CanFrame& frame) {
  link::Writer w(link::ToNode::CanRx);
  w.u16(frame.id).u8(frame.dlc).bytes(frame.data, frame.dlc).u32(frame.time_us);
  master_->send(w);
}

void QemuNodeSet::handle_common(const Frame& f, int bus_node, rt::TickLogBase* log) {
  link::Reader r = f.reader();
  if (f.is(link::ToHost::CanTx) && bus_node >= 0) {
    // The node took it only with a mailbox free, so the bus takes it too.
    setup_.bus->try_send(bus_node, read_can(r));
  } else if (f.is(link::ToHost::Trace) && log != nullptr) {
    while (r.left() >= rt::kTickRecordBytes) {
      rt::TickRecord rec;
      rec.tick = r.u32();
      rec.duration_us = r.u16();
      rec.slot = r.u8();
      rec.machine = r.u8();
      rec.edge = r.u8();
      log->record(rec);
    }
  }
}

void QemuNodeSet::run_tick(uint64_t k, bool probe, bool points, std::string& lrf_commands,
                           std::vector<std::pair<float, float>>& laser_hits) {
  const auto k32 = static_cast<uint32_t>(k);
  auto tick = [this](QemuNode& node, uint32_t t, int bus_node, uint8_t flags) {
    link::Writer w(link::ToNode::Tick);
    w.u32(t).u8(static_cast<uint8_t>(setup_.bus->free_mailboxes(bus_node))).u8(flags);
    node.send(w);
    node.flush();
  };
  tick(*compass_, setup_.compass_first_tick + k32, setup_.compass_node, 0);
  tick(*gps_lrf_, setup_.gps_lrf_first_tick + k32, setup_.gps_lrf_node, 0);
  const msg::EncoderCounts enc = setup_.read_encoders();
  link::Writer e(link::ToNode::Encoders);
  e.u16(enc.left).u16(enc.right);
  master_->send(e);
  tick(*master_, setup_.master_first_tick + k32, setup_.master_node,
       static_cast<uint8_t>((probe ? link::kTickProbe : 0) | (points ? link::kTickPoints : 0)));

  for (const Frame& f : compass_->collect_until(link::ToHost::TickDone)) {
    handle_common(f, setup_.compass_node, setup_.compass_log);
  }
  for (const Frame& f : gps_lrf_->collect_until(link::ToHost::TickDone)) {
    handle_common(f, setup_.gps_lrf_node, setup_.gps_lrf_log);
    link::Reader r = f.reader();
    if (f.is(link::ToHost::Baud)) {
      r.u8();
      setup_.lrf_bitrate(r.u32());
    } else if (f.is(link::ToHost::Bytes)) {
      r.u8();
      lrf_commands.append(reinterpret_cast<const char*>(r.here()), r.left());
    }
  }
  bool probed = false;
  for (const Frame& f : master_->collect_until(link::ToHost::TickDone)) {
    handle_common(f, setup_.master_node, setup_.master_log);
    link::Reader r = f.reader();
    if (f.is(link::ToHost::Pwm)) {
      msg::PwmDuty d;
      for (double& x : d.duty) x = r.f64();
      setup_.write_pwm(d);
    } else if (f.is(link::ToHost::Points)) {
      while (r.left() >= 8) {
        const float x = r.f32();
        const float y = r.f32();
        laser_hits.emplace_back(x, y);
      }
    } else if (f.is(link::ToHost::Probe)) {
      probe_ = sim::MasterProbe{};
      probe_.est_x_m = r.f64();
      probe_.est_y_m = r.f64();
      probe_.est_heading_rad = r.f64();
      probe_.vt_x_m = r.f64();
      probe_.vt_y_m = r.f64();
      probe_.cmd_heading_rad = r.f64();
      probe_.cmd_speed_mps = r.f64();
      probe_.follower_state = r.u8();
      probed = true;
    } else if (f.is(link::ToHost::Track) && probed) {
      probe_.tracks.push_back(read_track(r));
    } else if (f.is(link::ToHost::TickDone)) {
      r.u32();
      r.u32();
      const uint8_t flags = r.u8();
      master_tick_.waypoints_done = (flags & link::kDoneWaypointsDone) != 0;
      master_tick_.controller_stopped = (flags & link::kDoneControllerStopped) != 0;
      master_tick_.scans_mapped = r.u32();
      master_tick_.waypoint_index = r.u8();
    }
  }
}

sim::NodeFinal QemuNodeSet::finish() {
  sim::NodeFinal fin;
  struct {
    QemuNode* node;
    const char* name;
    const rt::SchedulerCore* scheduler;
  } nodes[] = {{compass_.get(), "compass", &compass::scheduler()},
               {gps_lrf_.get(), "gps_lrf", &gps_lrf::scheduler()},
               {master_.get(), "master", &master::scheduler()}};
  for (auto& n : nodes) {
    link::Writer w(link::ToNode::Report);
    n.node->send(w);
    n.node->flush();
  }
  auto ptem = std::make_shared<ptem::Ptem>(setup_.master.mapper.restricted_level);
  for (auto& n : nodes) {
    TargetNode tn;
    tn.node = n.name;
    tn.clock_ratio = n.node->hello().clock_ratio();
    std::string text;
    for (const Frame& f : n.node->collect_until(link::ToHost::ReportDone)) {
      link::Reader r = f.reader();
      if (f.is(link::ToHost::SlotStats)) {
        const uint8_t i = r.u8();
        if (i >= n.scheduler->slot_count()) throw std::runtime_error(std::string(n.name) + ": statistics of a slot it does not have");
        sim::SlotFigures s;
        s.node = n.name;
        s.slot = n.scheduler->slot(i).name;
        s.period_ticks = n.scheduler->slot(i).period_ticks;
        s.runs = r.u32();
        s.min_us = r.u32();
        s.max_us = r.u32();
        s.total_us = r.u64();
        s.overruns = r.u32();
        s.slips = r.u32();
        fin.slots.push_back(s);
        TargetSlot t;
        t.node = s.node;
        t.slot = s.slot;
        t.period_ticks = s.period_ticks;
        t.runs = s.runs;
        t.max_instructions = static_cast<uint64_t>(s.max_us * kInstructionsPerTargetUs);
        t.total_instructions = static_cast<uint64_t>(static_cast<double>(s.total_us) * kInstructionsPerTargetUs);
        t.mean_instructions = s.runs == 0 ? 0.0 : static_cast<double>(t.total_instructions) / s.runs;
        t.overruns = s.overruns;
        // Mean per release over the period: instructions per base tick (1 ms).
        t.cpu_share = s.period_ticks == 0 ? 0.0 : t.mean_instructions / s.period_ticks / (kTargetCpuHz / 1000.0);
        tn.cpu_share += t.cpu_share;
        target_slots_.push_back(t);
      } else if (f.is(link::ToHost::Counter)) {
        const uint8_t id = r.u8();
        const uint32_t v = r.u32();
        if (n.node == gps_lrf_.get()) {
          switch (id) {
            case 1: fin.gps_lrf_scans_sent = v; break;
            case 2: fin.gps_lrf_scans_refused = v; break;
            case 3: fin.gps_lrf_nmea_rejected = v; break;
            case 4: fin.gps_lrf_scip_errors = v; break;
            case 5: fin.gps_lrf_can_dropped = v; break;
            default: break;
          }
        } else if (n.node == master_.get()) {
          uint32_t* fields[] = {&fin.master.scans_received,   &fin.master.scans_dropped, &fin.master.scans_unusable,
                                &fin.master.scans_mapped,     &fin.master.compass_samples, &fin.master.gps_fixes,
                                &fin.master.can_rx_overflows, &fin.master.can_dropped,   &fin.follower_traps,
                                &fin.follower_side_switches};
          if (id >= 1 && id <= 10) *fields[id - 1] = v;
          if (id == 11) {
            constexpr size_t kStates = sizeof guidance::Follower::kStateNames / sizeof guidance::Follower::kStateNames[0];
            fin.follower_state = v < kStates ? guidance::Follower::kStateNames[v] : "?";
          }
        }
      } else if (f.is(link::ToHost::Track)) {
        fin.tracks.push_back(read_track(r));
      } else if (f.is(link::ToHost::Gaussian)) {
        const double x = r.f64(), y = r.f64(), rho = r.f64();
        ptem->add(Eigen::Vector2d(x, y), rho);
      } else if (f.is(link::ToHost::Text)) {
        text.append(f.payload.begin(), f.payload.end());
      } else if (f.is(link::ToHost::ReportDone)) {
        tn.link_dropped_node = r.u32();
        tn.link_gaps_node = r.u32();
        tn.trace_dropped = r.u32();
        tn.stack_used = r.u32();
        tn.stack_size = r.u32();
      }
    }
    if (n.node == compass_.get()) fin.compass_status = text;
    if (n.node == gps_lrf_.get()) fin.gps_lrf_status = text;
    if (n.node == master_.get()) fin.master_status = text;
    tn.link_bytes_to_node = n.node->bytes_sent();
    tn.link_bytes_from_node = n.node->bytes_received();
    tn.link_dropped_host = n.node->link_stats().dropped();
    tn.link_gaps_host = n.node->link_stats().seq_gaps;
    tn.wait_s = n.node->wait_s();
    target_nodes_.push_back(tn);
  }
  fin.threat = [ptem](double x, double y) { return ptem->value(Eigen::Vector2d(x, y)); };
  fin.restricted_level = ptem->restricted_level();
  return fin;
}

}  // namespace ugv::hostsim::pil
