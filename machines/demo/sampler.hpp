#pragma once
// Sampler: polled every base tick. A synthetic sensor whose value ramps towards
// the commanded set point (2 units per tick) plus 5 while the heartbeat is on.
//
//   ┌────────┐ warmed_up  ┌──────────┐ saturate (value >= 95) ┌───────────┐
//   │ Warmup │──────────▶│ Tracking │──────────────────────▶│ Saturated │
//   └────────┘ (5 ticks)  └──────────┘◀──────────────────────└───────────┘
//                                      recover (value < 60)
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::demo {

enum class SamplerState : uint8_t { Warmup, Tracking, Saturated };

class Sampler final : public rt::PolledMachine<Sampler, SamplerState> {
 public:
  using State = SamplerState;
  static constexpr const char* kName = "demo.sampler";
  static constexpr const char* kStateNames[] = {"Warmup", "Tracking", "Saturated"};
  static const rt::Rule<Sampler, State> kTable[3];

  explicit Sampler(const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Warmup) {}

  // The commanded set point (same rate), the heartbeat LED (slower, so a unit
  // delay) and the sampled value (to a slower reader). An input left unbound
  // reads as 0 / off.
  rt::In<int32_t> setpoint;
  rt::In<bool> heartbeat;
  rt::Out<int32_t> value_out;
  static constexpr auto kInputs = rt::inputs(&Sampler::setpoint, &Sampler::heartbeat);

  int32_t value() const { return value_; }

  void on_release();

 private:
  bool warm() { return releases_ >= 5; }
  bool high() { return value_ >= 95; }
  bool low() { return value_ < 60; }

  int32_t level_ = 0;
  int32_t value_ = 0;
  uint32_t releases_ = 0;
};

inline constexpr rt::Rule<Sampler, SamplerState> Sampler::kTable[3] = {
    {State::Warmup, State::Tracking, "warmed_up", &Sampler::warm, nullptr},
    {State::Tracking, State::Saturated, "saturate", &Sampler::high, nullptr},
    {State::Saturated, State::Tracking, "recover", &Sampler::low, nullptr},
};

}  // namespace ugv::demo
