#pragma once
// SlotStep: a node's own work inside a slot — reading a board input, fanning a
// machine's output out to the rate transitions of the slots that read it — as a
// machine, so that it runs in its slot's order, is timed with the slot and shows
// in the tick log like every other function.
//
//   ┌──────┐ first_run ┌─────────┐
//   │ Idle │─────────▶│ Running │  (runs its step at every release)
//   └──────┘           └─────────┘
#include <cstdint>

#include "runtime/machine.hpp"

namespace ugv::nodes {

enum class SlotStepState : uint8_t { Idle, Running };

class SlotStep final : public rt::PolledMachine<SlotStep, SlotStepState> {
 public:
  using State = SlotStepState;
  static constexpr const char* kName = "node.step";
  static constexpr const char* kStateNames[] = {"Idle", "Running"};
  static const rt::Rule<SlotStep, State> kTable[1];
  using Run = void (*)(void* context, uint32_t tick);

  SlotStep(Run run, void* context, const char* instance_name)
      : PolledMachine(instance_name, State::Idle), run_(run), context_(context) {}

  void on_release() { run_(context_, current_release().tick); }

 private:
  Run run_;
  void* context_;
};

inline constexpr rt::Rule<SlotStep, SlotStepState> SlotStep::kTable[1] = {
    {State::Idle, State::Running, "first_run", nullptr, nullptr},
};

}  // namespace ugv::nodes
