#pragma once
// GpsAiding: polled in the dead-reckoning slot right after DeadReckoning (so a
// fix of this very tick finds the history entry it needs; a correction
// re-publishes the pose of the same tick).
// Pulls the dead-reckoned position towards fresh GPS fixes (already in NF, see
// machines/geo/local_frame.hpp) with a complementary correction weighted by fix
// quality, and refuses fixes that jump farther than the vehicle could have driven.
//
//   ┌───────┐  first_fix     ┌────────┐  gps_lost (no fix accepted  ┌──────────┐
//   │ NoFix │──────────────▶│ Aiding │────  for lost_ticks) ──────▶│ Holdover │
//   └───────┘ (a fix is      └────────┘◀────────────────────────────└──────────┘
//              accepted)                     reacquire (a fix is accepted)
//
// Dead reckoning alone goes on in NoFix and Holdover; the pose carries the
// msg::kGpsAided flag in Aiding only (from the release after the state changed).
//
// Each next fix, in every state:
//   quality  its gain g (RTK fixed highest, RTK float lower, DGPS lower still,
//            single point 0 = ignored by default); g = 0 means the fix is not used.
//   age      older than max_age_ticks (or from the future), or older than the
//            dead-reckoning history: not used (counted as stale).
//   jump     farther from the last accepted fix than max_speed·Δt plus both
//            fixes' noise margins, Δt between their sample times: rejected and
//            counted; the last accepted fix stays the reference, so the
//            allowance grows until a consistent fix is accepted again.
//   correct  p_dr += g·(fix − p_dr(sample time)): the innovation is taken
//            against the dead-reckoned position when the fix was measured, not
//            now, so a late fix of a moving vehicle does not pull it backwards.
//            The first fix ever accepted sets the position outright when
//            snap_first_fix (dead reckoning may have run from an arbitrary start).
//   With a gain g per fix at a fix rate f the position error decays with time
//   constant 1/(f·g): 0.25 s for RTK fixed at 20 Hz and the default 0.2.
//
// Input: set_fix() or a port (rt::RateTransition<msg::GpsFix>*, a fresh sequence
// number being a fresh fix).
#include <cstdint>

#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"
#include "msg/messages.hpp"

namespace ugv::dead_reckoning {

struct GpsAidingParams {
  double gain_rtk_fixed = 0.2;
  double gain_rtk_float = 0.05;
  double gain_dgps = 0.01;
  double gain_single = 0.0;
  // Noise allowance of a fix in the jump test, by quality.
  double margin_rtk_fixed_m = 0.1;
  double margin_rtk_float_m = 0.5;
  double margin_dgps_m = 2.0;
  double margin_single_m = 5.0;
  double max_speed_mps = 2.0;     // the vehicle's top speed
  uint32_t max_age_ticks = 250;   // older fixes are not used
  uint32_t lost_ticks = 2000;     // no fix accepted for this long: Holdover
  double base_tick_s = 0.001;
  bool snap_first_fix = true;
};

enum class GpsAidingState : uint8_t { NoFix, Aiding, Holdover };

class GpsAiding final : public rt::PolledMachine<GpsAiding, GpsAidingState> {
 public:
  using State = GpsAidingState;
  static constexpr const char* kName = "gps_aiding";
  static constexpr const char* kStateNames[] = {"NoFix", "Aiding", "Holdover"};
  static const rt::Rule<GpsAiding, State> kTable[3];

  explicit GpsAiding(DeadReckoning& dead_reckoning, const GpsAidingParams& params = {},
                     const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::NoFix), dr_(&dead_reckoning), params_(params) {}

  // Fixes on the master's clock (or set_fix() without a port).
  rt::In<msg::GpsFix> fixes;
  static constexpr auto kInputs = rt::inputs(&GpsAiding::fixes);
  void set_fix(const msg::GpsFix& fix) {
    fix_ = fix;
    pending_ = true;
  }

  // The gain and noise margin of a fix quality (0 gain: not used).
  double gain(msg::FixQuality q) const;
  double margin_m(msg::FixQuality q) const;

  uint32_t accepted() const { return accepted_; }
  uint32_t rejected() const { return rejected_; }  // jumps
  uint32_t stale() const { return stale_; }
  uint32_t ignored() const { return ignored_; }    // quality with gain 0
  // The last correction applied (metres, NF).
  double last_correction_x_m() const { return last_dx_m_; }
  double last_correction_y_m() const { return last_dy_m_; }

  void on_release();

 private:
  bool accepted_now() { return accepted_now_; }
  bool lost() {
    return have_last_ && static_cast<int64_t>(static_cast<int32_t>(now_ - last_accept_tick_)) >
                             static_cast<int64_t>(params_.lost_ticks);
  }
  void process(const msg::GpsFix& fix);

  DeadReckoning* dr_;
  GpsAidingParams params_;
  uint32_t fixes_seq_ = 0;
  msg::GpsFix fix_{};
  bool pending_ = false;

  uint32_t now_ = 0;
  bool accepted_now_ = false;
  bool have_last_ = false;
  msg::GpsFix last_{};
  uint32_t last_accept_tick_ = 0;
  double last_dx_m_ = 0.0, last_dy_m_ = 0.0;
  uint32_t accepted_ = 0, rejected_ = 0, stale_ = 0, ignored_ = 0;
};

inline constexpr rt::Rule<GpsAiding, GpsAidingState> GpsAiding::kTable[3] = {
    {State::NoFix, State::Aiding, "first_fix", &GpsAiding::accepted_now, nullptr},
    {State::Aiding, State::Holdover, "gps_lost", &GpsAiding::lost, nullptr},
    {State::Holdover, State::Aiding, "reacquire", &GpsAiding::accepted_now, nullptr},
};

}  // namespace ugv::dead_reckoning
