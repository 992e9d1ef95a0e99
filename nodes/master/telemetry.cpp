#include "nodes/master/telemetry.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::nodes::master {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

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
  // Values outside a signal's range are sent at its limit (the map's telemetry
  // signals saturate): a report must go out even when a value is wild, and the
  // limit says so. Headings are taken modulo 360°, counters wrap.
  CanFrame p = make_frame(message(id::telemetry_pose), now_us);
  encode(TelemetryPose{.x_m = pose.x_m, .y_m = pose.y_m, .heading_deg = pose.heading_rad * kRadToDeg}, p);
  send(p);
  CanFrame m = make_frame(message(id::telemetry_motion), now_us);
  encode(TelemetryMotion{.speed_mps = pose.speed_mps,
                         .yaw_rate_dps = pose.yaw_rate_radps * kRadToDeg,
                         .pose_time_us = pose.stamp_tick * msg::kTickUs},
         m);
  send(m);
  if (this->nav.bound()) {
    const NavReport& nav = this->nav.read(tick).value;
    CanFrame t = make_frame(message(id::telemetry_target), now_us);
    encode(TelemetryTarget{.vt_x_m = nav.vt_x_m,
                           .vt_y_m = nav.vt_y_m,
                           .waypoint_index = nav.waypoint_index,
                           .stop = nav.stop,
                           .vt_waiting = nav.vt_waiting,
                           .guidance_mode = nav.guidance_mode},
           t);
    send(t);
    TelemetryCommand command{.cmd_heading_deg = nav.cmd_heading_rad * kRadToDeg, .cmd_speed_mps = nav.cmd_speed_mps};
    if (wheels.bound()) {
      // Sent with a float's precision, as the command's other fields are.
      const msg::WheelCommand& w = wheels.read(tick).value;
      command.wheel_left_radps = static_cast<float>(w.left_radps);
      command.wheel_right_radps = static_cast<float>(w.right_radps);
    }
    CanFrame c = make_frame(message(id::telemetry_command), now_us);
    encode(command, c);
    send(c);
    for (uint8_t i = 0; i < nav.track_count && i < kReportTracks; ++i) {
      const TrackSummary& tr = nav.tracks[i];
      CanFrame f = make_frame(message(id::telemetry_track), now_us);
      encode(TelemetryTrack{.track_id = tr.id,
                            .centre_x_m = tr.x_m,
                            .centre_y_m = tr.y_m,
                            .radius_m = tr.r_m,
                            .hits = tr.hits},
             f);
      send(f);
    }
  }
  if (schedule_ != nullptr) {
    for (uint8_t i = 0; i < schedule_->slot_count(); ++i) {
      const rt::SlotStats& s = schedule_->stats(i);
      CanFrame f = make_frame(message(id::telemetry_slot), now_us);
      // A mean is at most the longest release: 32 bits hold it.
      const auto mean = static_cast<uint32_t>(s.runs == 0 ? 0 : s.total_us / s.runs);
      encode(TelemetrySlot{.slot = i, .max_us = s.max_us, .mean_us = mean, .overruns = s.overruns, .slips = s.slips},
             f);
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
