#pragma once
// Heartbeat: polled; toggles an LED at every release of its slot.
//
//   ┌─────┐  on   ┌────┐
//   │ Off │─────▶│ On │
//   └─────┘◀─────└────┘
//            off
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::demo {

enum class HeartbeatState : uint8_t { Off, On };

class Heartbeat final : public rt::PolledMachine<Heartbeat, HeartbeatState> {
 public:
  using State = HeartbeatState;
  static constexpr const char* kName = "demo.heartbeat";
  static constexpr const char* kStateNames[] = {"Off", "On"};
  static const rt::Rule<Heartbeat, State> kTable[2];

  explicit Heartbeat(const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Off) {}

  rt::Out<bool> led;

  bool led_on() const { return state() == State::On; }
  uint32_t beats() const { return beats_; }

 private:
  bool always() { return true; }
  void switch_on() {
    ++beats_;
    publish(true);
  }
  void switch_off() { publish(false); }
  void publish(bool on) {
    led.write(current_release().tick, on);
  }

  uint32_t beats_ = 0;
};

inline constexpr rt::Rule<Heartbeat, HeartbeatState> Heartbeat::kTable[2] = {
    {State::Off, State::On, "on", &Heartbeat::always, &Heartbeat::switch_on},
    {State::On, State::Off, "off", &Heartbeat::always, &Heartbeat::switch_off},
};

}  // namespace ugv::demo
