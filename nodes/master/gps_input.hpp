#pragma once
// GpsInput: the master's side of the GPS frames (machines/can/message_map.hpp,
// "Pairing GPS frames"): gps_position, gps_time and gps_status of one fix become
// one msg::GpsFix in NF on the master's clock, for GPS aiding in the
// dead-reckoning slot. Polled in the CAN receive slot after CanRx, whose handler
// feeds it, and after the gps_lrf NodeMonitor, whose clock offset converts the
// fix's sample time.
//
//   ┌──────────┐ origin (the first complete fix of an origin quality,   ┌───────┐
//   │ NoOrigin │────────  or the configured origin at the first fix) ──▶│ Ready │
//   └──────────┘                                                         └───────┘
//
// Pairing. A gps_position is held until the next gps_time. If their parity bits
// agree it is that fix's position; otherwise it is another fix's (a frame was
// lost) and is dropped. It is dropped after any gps_time, so that a fix without
// a position never inherits an older fix's. gps_status, carrying the same fix_seq
// as gps_time, completes the fix.
//
// NF (docs/design.md §4) has its origin at the first good fix: until then no fix can
// be converted (they are counted, and dead reckoning runs alone). A fix whose
// sample time cannot be put on the master's clock (no heartbeat of the gps_lrf
// node yet) is dropped and counted.
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/node_monitor.hpp"
#include "machines/dead_reckoning/gps_aiding.hpp"
#include "machines/geo/local_frame.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::nodes::master {

using msg::tick_of_local_us;

constexpr uint16_t quality_bit(msg::FixQuality q) {
  return static_cast<uint16_t>(1u << static_cast<uint8_t>(q));
}

struct GpsInputConfig {
  // NF origin: a surveyed point (e.g. the RTK base's site) or the first fix of
  // one of these qualities.
  bool origin_given = false;
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  uint16_t origin_qualities = quality_bit(msg::FixQuality::RtkFixed);
  uint32_t tick_us = 1000;  // master base tick
};

struct GpsInputCounters {
  uint32_t fixes = 0;            // complete fixes with a position, converted and passed on
  uint32_t without_position = 0; // quality 0: the receiver had no fix
  uint32_t before_origin = 0;
  uint32_t unpaired = 0;         // positions dropped for a parity mismatch, statuses without time
  uint32_t no_clock = 0;
  uint32_t bad_position = 0;     // outside the UTM domain of the origin
};

enum class GpsInputState : uint8_t { NoOrigin, Ready };

class GpsInput final : public rt::PolledMachine<GpsInput, GpsInputState> {
 public:
  using State = GpsInputState;
  static constexpr const char* kName = "master.gps_input";
  static constexpr const char* kStateNames[] = {"NoOrigin", "Ready"};
  static const rt::Rule<GpsInput, State> kTable[1];

  GpsInput(const GpsInputConfig& config, const can::NodeMonitor& gps_lrf_clock,
           const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::NoOrigin), config_(config), clock_(&gps_lrf_clock) {}

  // Each complete fix, in NF on the master's clock.
  rt::Out<msg::GpsFix> fixes;

  // Projects a given origin and takes the frame's expansion about it (nine map
  // projections: ~500 000 instructions on the Cortex-M3, 20 ms), for the node
  // to run once at boot outside its slots; without it the first fix's release
  // does it. An origin taken from the first good fix is projected there.
  void prepare();

  // CanRx handler for gps_position, gps_time and gps_status.
  void on_frame(const can::CanFrame& frame);
  static void handler(void* self, const can::CanFrame& frame) { static_cast<GpsInput*>(self)->on_frame(frame); }

  const geo::LocalFrame& frame() const { return frame_; }
  const GpsInputCounters& counters() const { return counters_; }
  // The newest fix passed on (valid once counters().fixes > 0).
  const msg::GpsFix& last_fix() const { return last_; }

  void on_release();

 private:
  bool origin_set() { return origin_now_; }
  void complete(uint8_t quality);

  GpsInputConfig config_;
  const can::NodeMonitor* clock_;
  geo::LocalFrame frame_{};
  // The fix being assembled.
  bool have_position_ = false;
  bool position_parity_ = false;
  double lat_deg_ = 0.0, lon_deg_ = 0.0;
  bool have_time_ = false;
  bool time_has_position_ = false;
  bool time_unpaired_ = false;
  uint8_t fix_seq_ = 0;
  uint32_t sample_us_ = 0;
  double fix_lat_deg_ = 0.0, fix_lon_deg_ = 0.0;
  // Completed, to be written at this release.
  bool pending_ = false;
  bool origin_now_ = false;
  bool origin_taken_ = false;  // the frame's origin is in use (given or the first good fix)
  uint32_t fix_local_us_ = 0;
  msg::GpsFix fix_{};
  msg::GpsFix last_{};
  GpsInputCounters counters_{};
};

inline constexpr rt::Rule<GpsInput, GpsInputState> GpsInput::kTable[1] = {
    {State::NoOrigin, State::Ready, "origin", &GpsInput::origin_set, nullptr},
};

}  // namespace ugv::nodes::master
