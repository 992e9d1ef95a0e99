#pragma once
// The vehicle's message vocabulary: every value that crosses from one machine to
// another, on one node or (through machines/can's codecs) between nodes. One
// type per quantity, units in the field names, SI inside (m, s, rad); sensor
// units (mm, degrees, counts) only where a field says so.
//
// Frames (docs/design.md §4): NF X = true north, Y = east; headings clockwise
// from north in (−π, π]; body x forward, y right. Stamps are base ticks of the
// master's clock unless a field says otherwise: stamps taken on other nodes are
// converted where they arrive, so an age is one unsigned subtraction.
#include <cstdint>

#include <Eigen/Core>

#include "msg/units.hpp"

namespace ugv::msg {

// Pose::flags
inline constexpr uint8_t kHeadingAbsolute = 1u << 0;  // a compass sample has been used
inline constexpr uint8_t kCompassFresh = 1u << 1;     // the newest one is fresh
inline constexpr uint8_t kGpsAided = 1u << 2;         // GPS fixes are accepted
inline constexpr uint8_t kEncodersValid = 1u << 3;    // counts have been received

// The vehicle's pose in NF: what dead reckoning publishes, the pose history
// interpolates, guidance and the controller steer by and the world's truth is.
struct Pose {
  double x_m = 0.0;             // NF north
  double y_m = 0.0;             // NF east
  double heading_rad = 0.0;     // (−π, π], clockwise from north
  double speed_mps = 0.0;       // along the heading, negative when reversing
  double yaw_rate_radps = 0.0;  // clockwise positive
  uint32_t stamp_tick = 0;      // when the pose was valid
  uint8_t flags = 0;            // k* above
  bool valid = false;           // may be steered by (false before the first pose, without fresh encoders)

  Eigen::Vector2d position_m() const { return Eigen::Vector2d(x_m, y_m); }
};

// The two free-running quadrature counters of the tracks.
struct EncoderCounts {
  uint16_t left = 0;
  uint16_t right = 0;
};

// A true heading of the compass and when it was measured.
struct CompassSample {
  double heading_rad = 0.0;
  uint32_t sample_tick = 0;
};

// The NMEA GGA fix quality indicator.
enum class FixQuality : uint8_t {
  Invalid = 0,
  Single = 1,
  Dgps = 2,
  Pps = 3,
  RtkFixed = 4,
  RtkFloat = 5,
  Estimated = 6,
  Manual = 7,
  Simulated = 8,
};

// A GPS position in NF and when it was measured.
struct GpsFix {
  double x_m = 0.0;
  double y_m = 0.0;
  FixQuality quality = FixQuality::Invalid;
  uint32_t sample_tick = 0;
};

// The waypoint manager's view of the mission.
struct WaypointStatus {
  Eigen::Vector2d current_nf_m{0.0, 0.0};  // the waypoint being pursued (the last one once done)
  uint8_t index = 0;                       // of current_nf_m in the list
  uint8_t count = 0;                       // waypoints in the list
  uint16_t generation = 0;                 // +1 for every list that takes effect
  bool active = false;                     // a mission is loaded and not finished
  bool stop = false;                       // the vehicle is inside the last waypoint's circle
};

// The virtual target the follower pursues.
struct VtStatus {
  Eigen::Vector2d p_nf_m{0.0, 0.0};
  bool active = false;   // moving, waiting or leashed: there is something to pursue
  bool waiting = false;  // parked on a waypoint until the vehicle reaches its circle
};

// What guidance is doing (telemetry's guidance_mode).
enum class GuidanceMode : uint8_t { Pursue = 0, Skirt = 1, Escape = 2, Stopped = 3 };

// Guidance's output, which the tank controller follows.
struct GuidanceCommand {
  double heading_rad = 0.0;  // NF, (−π, π]
  double speed_mps = 0.0;    // ≥ 0
  uint32_t stamp_tick = 0;   // the release that computed it (its age tells a dead nav slot)
  bool stop = false;         // the mission is finished: the controller must hold the vehicle
  bool valid = false;        // false until guidance has produced a command
  GuidanceMode mode = GuidanceMode::Stopped;
};

// When the sensor data guidance depends on was last measured.
struct SensorStamps {
  uint32_t scan_tick = 0;  // the laser scan last integrated into the map
  bool scan_seen = false;
};

// The tank controller's output: the sprockets' angular speeds.
struct WheelCommand {
  double left_radps = 0.0;
  double right_radps = 0.0;
  uint32_t stamp_tick = 0;
  bool enable = false;      // false: hold the vehicle (all PWM channels at zero)
  uint8_t hold_causes = 0;  // why it is held (the controller's cause bits), 0 when driving
};

// The four H-bridge channels.
enum PwmChannel : uint8_t { kRightForward = 0, kRightBack = 1, kLeftForward = 2, kLeftBack = 3, kPwmChannels = 4 };

struct PwmDuty {
  double duty[kPwmChannels] = {0.0, 0.0, 0.0, 0.0};  // 0 … 1
};

}  // namespace ugv::msg
