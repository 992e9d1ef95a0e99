#include "nodes/master/telemetry.hpp"

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

namespace ugv::nodes::master {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

uint64_t saturate_u16(uint32_t v) { return v > 0xFFFFu ? 0xFFFFu : v; }

}  // namespace

void Telemetry::send(can::CanFrame& f) {
  if (tx_ == nullptr) return;
  const can::SendResult r = tx_->send(f);
  if (r == can::SendResult::dropped || r == can::SendResult::invalid) ++refused_;
}

void Telemetry::on_release() {
  const uint32_t tick = current_release().tick;
  if (!pose.bound()) return;
  const rt::Sample<msg::Pose>& p = pose.read(tick);
  have_pose_ = p.seq != 0;
  if (have_pose_) report(tick, p.value);
}

void Telemetry::report(uint32_t tick, const msg::Pose& pose) {
  using namespace can;
  const uint32_t now_us = tick * msg::kTickUs;
  // Values outside a signal's range are sent at its limit (pack_saturated): a
  // report must go out even when a value is wild, and the limit says so.
  CanFrame p = make_frame(message(id::telemetry_pose), now_us);
  pack_saturated(p, telemetry_pose::x_m, pose.x_m);
  pack_saturated(p, telemetry_pose::y_m, pose.y_m);
  pack_cyclic(p, telemetry_pose::heading_deg, pose.heading_rad * kRadToDeg, 360.0);
  send(p);
  CanFrame m = make_frame(message(id::telemetry_motion), now_us);
  pack_saturated(m, telemetry_motion::speed_mps, pose.speed_mps);
  pack_saturated(m, telemetry_motion::yaw_rate_dps, pose.yaw_rate_radps * kRadToDeg);
  pack_raw(m, telemetry_motion::pose_time_us, static_cast<int64_t>(pose.stamp_tick * msg::kTickUs));
  send(m);
  if (this->nav.bound()) {
    const NavReport& nav = this->nav.read(tick).value;
    CanFrame t = make_frame(message(id::telemetry_target), now_us);
    pack_saturated(t, telemetry_target::vt_x_m, nav.vt_x_m);
    pack_saturated(t, telemetry_target::vt_y_m, nav.vt_y_m);
    pack_raw(t, telemetry_target::waypoint_index, nav.waypoint_index);
    pack_raw(t, telemetry_target::stop, nav.stop ? 1 : 0);
    pack_raw(t, telemetry_target::vt_waiting, nav.vt_waiting ? 1 : 0);
    pack_raw(t, telemetry_target::guidance_mode, nav.guidance_mode);
    send(t);
    CanFrame c = make_frame(message(id::telemetry_command), now_us);
    pack_cyclic(c, telemetry_command::cmd_heading_deg, nav.cmd_heading_rad * kRadToDeg, 360.0);
    pack_saturated(c, telemetry_command::cmd_speed_mps, nav.cmd_speed_mps);
    if (wheels.bound()) {
      // Sent with a float's precision, as the command's other fields are.
      const msg::WheelCommand& w = wheels.read(tick).value;
      pack_saturated(c, telemetry_command::wheel_left_radps, static_cast<float>(w.left_radps));
      pack_saturated(c, telemetry_command::wheel_right_radps, static_cast<float>(w.right_radps));
    }
    send(c);
    for (uint8_t i = 0; i < nav.track_count && i < kReportTracks; ++i) {
      const TrackSummary& tr = nav.tracks[i];
      CanFrame f = make_frame(message(id::telemetry_track), now_us);
      pack_raw(f, telemetry_track::track_id, tr.id & 0xFFu);
      pack_saturated(f, telemetry_track::centre_x_m, tr.x_m);
      pack_saturated(f, telemetry_track::centre_y_m, tr.y_m);
      pack_saturated(f, telemetry_track::radius_m, tr.r_m);
      pack_raw(f, telemetry_track::hits, tr.hits > 15 ? 15 : tr.hits);
      send(f);
    }
  }
  if (schedule_ != nullptr) {
    for (uint8_t i = 0; i < schedule_->slot_count(); ++i) {
      const rt::SlotStats& s = schedule_->stats(i);
      CanFrame f = make_frame(message(id::telemetry_slot), now_us);
      pack_raw(f, telemetry_slot::slot, i);
      pack_raw(f, telemetry_slot::max_us, static_cast<int64_t>(saturate_u16(s.max_us)));
      const uint64_t mean = s.runs == 0 ? 0 : s.total_us / s.runs;
      pack_raw(f, telemetry_slot::mean_us, static_cast<int64_t>(mean > 0xFFFFu ? 0xFFFFu : mean));
      pack_raw(f, telemetry_slot::overruns, s.overruns & 0xFFFFu);
      pack_raw(f, telemetry_slot::slips, s.slips & 0xFFu);
      send(f);
    }
  }
  ++reports_;
}

void NavReporter::on_release() {
  const uint32_t tick = current_release().tick;
  NavReport& r = report.begin_write(tick);  // in place: 0.5 KiB
  const msg::VtStatus& v = vt.read(tick).value;
  const msg::GuidanceCommand& c = command.read(tick).value;
  r.vt_x_m = static_cast<float>(v.p_nf_m.x());
  r.vt_y_m = static_cast<float>(v.p_nf_m.y());
  r.cmd_heading_rad = static_cast<float>(c.heading_rad);
  r.cmd_speed_mps = static_cast<float>(c.speed_mps);
  r.waypoint_index = waypoints.read(tick).value.index;
  r.guidance_mode = static_cast<uint8_t>(c.mode);
  r.stop = c.stop;
  r.vt_waiting = v.waiting;
  r.track_count = 0;
  const mapper::TrackTable& t = tracks.model();
  for (uint8_t i = 0; i < t.size() && r.track_count < kReportTracks; ++i) {
    const mapper::Track& k = t.track(i);
    if (!k.confirmed) continue;
    TrackSummary& s = r.tracks[r.track_count++];
    s.x_m = k.x_m;
    s.y_m = k.y_m;
    s.r_m = k.r_m;
    s.id = k.id;
    s.hits = static_cast<uint8_t>(k.hits > 255 ? 255 : k.hits);
  }
  report.commit(tick);
}

}  // namespace ugv::nodes::master

UGV_REGISTER_MACHINE(ugv::nodes::master::Telemetry);
UGV_REGISTER_MACHINE(ugv::nodes::master::NavReporter);
