#include "nodes/master/telemetry.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::nodes::master {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

}  // namespace

void Telemetry::send(can::CanFrame& f) {
  if (ports_.tx == nullptr) return;
  const can::SendResult r = ports_.tx->send(f);
  if (r == can::SendResult::dropped || r == can::SendResult::invalid) ++refused_;
}

void Telemetry::on_release() {
  const uint32_t tick = current_release().tick;
  if (ports_.pose == nullptr) return;
  const rt::Sample<dead_reckoning::Pose>& pose = ports_.pose->read(tick);
  have_pose_ = pose.seq != 0;
  if (have_pose_) report(tick, pose.value);
}

void Telemetry::report(uint32_t tick, const dead_reckoning::Pose& pose) {
  using namespace can;
  const uint32_t now_us = tick * ports_.tick_us;
  // Values outside a signal's range are sent at its limit (the map's telemetry
  // signals saturate): a report must go out even when a value is wild, and the
  // limit says so. Headings are taken modulo 360°, counters wrap.
  CanFrame p = make_frame(message(id::telemetry_pose), now_us);
  encode(TelemetryPose{.x_m = pose.x_m, .y_m = pose.y_m, .heading_deg = pose.heading_rad * kRadToDeg}, p);
  send(p);
  CanFrame m = make_frame(message(id::telemetry_motion), now_us);
  encode(TelemetryMotion{.speed_mps = pose.speed_mps,
                         .yaw_rate_dps = pose.yaw_rate_radps * kRadToDeg,
                         .pose_time_us = pose.tick * ports_.tick_us},
         m);
  send(m);
  if (ports_.nav != nullptr) {
    const NavReport& nav = ports_.nav->read(tick).value;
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
    if (ports_.control != nullptr) {
      const ControlReport& ctl = ports_.control->read(tick).value;
      command.wheel_left_radps = ctl.left_radps;
      command.wheel_right_radps = ctl.right_radps;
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
  if (ports_.schedule != nullptr) {
    for (uint8_t i = 0; i < ports_.schedule->slot_count(); ++i) {
      const rt::SlotStats& s = ports_.schedule->stats(i);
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

}  // namespace ugv::nodes::master

UGV_REGISTER_MACHINE(ugv::nodes::master::Telemetry);
