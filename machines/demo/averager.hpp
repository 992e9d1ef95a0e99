#pragma once
// Averager: polled every 10 ticks; mean of the last four samples it was given
// (the sampler's value held by a zero-order-hold rate transition).
//
//   ┌─────────┐ first_sample ┌────────┐ high (mean >= 80) ┌──────┐
//   │ Waiting │────────────▶│ Normal │─────────────────▶│ High │
//   └─────────┘ (seq > 0)    └────────┘◀─────────────────└──────┘
//                                        normal (mean < 50)
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::demo {

enum class AveragerState : uint8_t { Waiting, Normal, High };

class Averager final : public rt::PolledMachine<Averager, AveragerState> {
 public:
  using State = AveragerState;
  static constexpr const char* kName = "demo.averager";
  static constexpr const char* kStateNames[] = {"Waiting", "Normal", "High"};
  static const rt::Rule<Averager, State> kTable[3];

  explicit Averager(const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Waiting) {}

  rt::In<int32_t> samples;
  static constexpr auto kInputs = rt::inputs(&Averager::samples);

  int32_t mean() const { return mean_; }

  void on_release();

 private:
  bool have_sample() { return seq_ > 0; }
  bool mean_high() { return mean_ >= 80; }
  bool mean_normal() { return mean_ < 50; }

  uint32_t seq_ = 0;
  int32_t history_[4] = {};
  uint32_t count_ = 0;
  int32_t mean_ = 0;
};

inline constexpr rt::Rule<Averager, AveragerState> Averager::kTable[3] = {
    {State::Waiting, State::Normal, "first_sample", &Averager::have_sample, nullptr},
    {State::Normal, State::High, "high", &Averager::mean_high, nullptr},
    {State::High, State::Normal, "normal", &Averager::mean_normal, nullptr},
};

}  // namespace ugv::demo
