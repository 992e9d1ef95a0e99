#include "nodes/master/telemetry.hpp"

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

namespace ugv::nodes::master {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

uint64_t saturate_u16(uint32_t v) { return v > 0xFFFFu ? 0xFFFFu : v; }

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
  pack_raw(m, telemetry_motion::pose_time_us, static_cast<int64_t>(pose.tick * ports_.tick_us));
  send(m);
  if (ports_.nav != nullptr) {
    const NavReport& nav = ports_.nav->read(tick).value;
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
    if (ports_.control != nullptr) {
      const ControlReport& ctl = ports_.control->read(tick).value;
      pack_saturated(c, telemetry_command::wheel_left_radps, ctl.left_radps);
      pack_saturated(c, telemetry_command::wheel_right_radps, ctl.right_radps);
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
  if (ports_.schedule != nullptr) {
    for (uint8_t i = 0; i < ports_.schedule->slot_count(); ++i) {
      const rt::SlotStats& s = ports_.schedule->stats(i);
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

}  // namespace ugv::nodes::master

UGV_REGISTER_MACHINE(ugv::nodes::master::Telemetry);
