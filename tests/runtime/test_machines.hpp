#pragma once
// Small machines used by the runtime's own tests (excluded from the coverage gate).
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/rate_transition.hpp"

namespace ugv::rt::test {

enum class ToggleState : uint8_t { A, B, C };
enum class ToggleEdge : uint8_t { ab, bc, ca, aa };

// Event-fed: item 'b' goes A->B, 'c' B->C, 'a' C->A, 's' A->A; 'X' asks for B->C
// whatever the state (illegal outside B); 'D' asks for two edges in one item.
class Toggle final : public EventMachine<Toggle, ToggleState, ToggleEdge, uint8_t> {
 public:
  using State = ToggleState;
  using E = ToggleEdge;
  static constexpr bool kTestOnly = true;
  static constexpr const char* kName = "test.toggle";
  static constexpr const char* kStateNames[] = {"A", "B", "C"};
  static constexpr Edge<State, E> kTable[] = {
      {E::ab, State::A, State::B, "ab"},
      {E::bc, State::B, State::C, "bc"},
      {E::ca, State::C, State::A, "ca"},
      {E::aa, State::A, State::A, "aa"},
  };
  Toggle() : EventMachine("toggle", State::A) {}

  void on_item(uint8_t item) {
    switch (item) {
      case 'b': go(E::ab); break;
      case 'c': go(E::bc); break;
      case 'a': go(E::ca); break;
      case 's': go(E::aa); break;
      case 'X': go(E::bc); break;
      case 'D':
        go(E::ab);
        go(E::bc);
        break;
      default: break;
    }
  }
};

enum class LadderState : uint8_t { Low, Mid, High };

// Polled: from Low two rules whose conditions both hold; from Mid to High when
// `go_high` is set (checks first-true-wins and one transition per release).
class Ladder final : public PolledMachine<Ladder, LadderState> {
 public:
  using State = LadderState;
  static constexpr bool kTestOnly = true;
  static constexpr const char* kName = "test.ladder";
  static constexpr const char* kStateNames[] = {"Low", "Mid", "High"};
  static const Rule<Ladder, State> kTable[4];

  Ladder() : PolledMachine("ladder", State::Low) {}
  bool go_high = true;
  uint32_t releases = 0;
  uint32_t actions = 0;
  void on_release() { ++releases; }

 private:
  bool yes() { return true; }
  bool high_wanted() { return go_high; }
  void act() { ++actions; }
};

inline constexpr Rule<Ladder, LadderState> Ladder::kTable[4] = {
    {State::Low, State::Mid, "low_mid", &Ladder::yes, &Ladder::act},
    {State::Low, State::High, "low_high", &Ladder::yes, &Ladder::act},
    {State::Mid, State::High, "mid_high", &Ladder::high_wanted, nullptr},
    {State::High, State::Low, "high_low", nullptr, nullptr},
};

enum class ProbeState : uint8_t { Run };

// Records the ticks of its releases and what it read or wrote.
class Probe final : public PolledMachine<Probe, ProbeState> {
 public:
  using State = ProbeState;
  static constexpr bool kTestOnly = true;
  static constexpr const char* kName = "test.probe";
  static constexpr const char* kStateNames[] = {"Run"};
  static const Rule<Probe, State> kTable[1];
  static constexpr int kMax = 256;

  explicit Probe(const char* name = "probe") : PolledMachine(name, State::Run) {}

  void reset() { count = 0; }
  void on_release() {
    const uint32_t tick = current_release().tick;
    if (writes != nullptr) writes->write(tick, tick);
    const Sample<uint32_t>* s = reads != nullptr ? &reads->read(tick) : nullptr;
    if (count < kMax) {
      ticks[count] = tick;
      seen_value[count] = s != nullptr ? s->value : 0;
      seen_seq[count] = s != nullptr ? s->seq : 0;
    }
    ++count;
    if (spend_us != nullptr) *spend_us += cost_us;
  }

  RateTransition<uint32_t>* writes = nullptr;
  RateTransition<uint32_t>* reads = nullptr;
  uint32_t* spend_us = nullptr;
  uint32_t cost_us = 0;
  uint32_t ticks[kMax] = {};
  uint32_t seen_value[kMax] = {};
  uint32_t seen_seq[kMax] = {};
  int count = 0;
};

inline constexpr Rule<Probe, ProbeState> Probe::kTable[1] = {
    {State::Run, State::Run, "tick", nullptr, nullptr},
};

// What the machines with entry and exit actions did, in order: one letter per
// action, and the state each action saw.
struct ActionLog {
  static constexpr uint8_t kMax = 32;
  char what[kMax + 1] = {};
  uint8_t seen[kMax] = {};
  uint8_t n = 0;
  void note(char c, uint8_t state) {
    if (n < kMax) {
      what[n] = c;
      seen[n] = state;
      ++n;
    }
  }
  // The letters since the last call equal `expected`.
  bool took(const char* expected) {
    uint8_t i = 0;
    while (expected[i] != '\0' && i < n && expected[i] == what[i]) ++i;
    const bool same = expected[i] == '\0' && i == n;
    clear();
    return same;
  }
  void clear() {
    for (uint8_t i = 0; i < kMax; ++i) what[i] = '\0';
    n = 0;
  }
};

enum class DoorState : uint8_t { Closed, Open, Locked };
enum class DoorEdge : uint8_t { open, close, lock, unlock, slam };

// Event-fed, with entry and exit actions: Open has both ('O' entered, 'o' left),
// Locked an entry only ('L'), Closed none. Item 'o' opens, 'c' closes, 'l'
// locks, 'u' unlocks, 's' slams an open door (Open -> Open); each notes 't'
// before its go(). 'X' asks for unlock whatever the state; 'D' for open and
// close in one item.
class Door final : public EventMachine<Door, DoorState, DoorEdge, uint8_t> {
 public:
  using State = DoorState;
  using E = DoorEdge;
  static constexpr bool kTestOnly = true;
  static constexpr const char* kName = "test.door";
  static constexpr const char* kStateNames[] = {"Closed", "Open", "Locked"};
  static constexpr Edge<State, E> kTable[] = {
      {E::open, State::Closed, State::Open, "open"},
      {E::close, State::Open, State::Closed, "close"},
      {E::lock, State::Closed, State::Locked, "lock"},
      {E::unlock, State::Locked, State::Closed, "unlock"},
      {E::slam, State::Open, State::Open, "slam"},
  };
  static const StateActions<Door, State> kStateActions[2];
  Door() : EventMachine("door", State::Closed) {}

  ActionLog log;
  bool went = false;  // what the last go() returned

  void on_item(uint8_t item) {
    switch (item) {
      case 'o': step(E::open); break;
      case 'c': step(E::close); break;
      case 'l': step(E::lock); break;
      case 'u': step(E::unlock); break;
      case 's': step(E::slam); break;
      case 'X': step(E::unlock); break;
      case 'D':
        step(E::open);
        step(E::close);
        break;
      default: break;
    }
  }

 private:
  void step(E edge) {
    log.note('t', state_index());
    went = go(edge);
  }
  void entered_open() { log.note('O', state_index()); }
  void left_open() { log.note('o', state_index()); }
  void entered_locked() { log.note('L', state_index()); }
};

inline constexpr StateActions<Door, DoorState> Door::kStateActions[2] = {
    {State::Locked, &Door::entered_locked, nullptr},
    {State::Open, &Door::entered_open, &Door::left_open},
};

enum class PumpState : uint8_t { Off, Run, Purge };

// Polled, with entry and exit actions: Run has both ('R' entered, 'r' left),
// Purge an exit only ('p'); every rule's action notes 't', on_release 'b' and
// after_rules 'a'. Off -> Run when `start`; Run -> Run when `kick`; Run ->
// Purge when `stop`; Purge -> Off unconditionally.
class Pump final : public PolledMachine<Pump, PumpState> {
 public:
  using State = PumpState;
  static constexpr bool kTestOnly = true;
  static constexpr const char* kName = "test.pump";
  static constexpr const char* kStateNames[] = {"Off", "Run", "Purge"};
  static const Rule<Pump, State> kTable[4];
  static const StateActions<Pump, State> kStateActions[2];

  Pump() : PolledMachine("pump", State::Off) {}
  bool start = false;
  bool kick = false;
  bool stop = false;
  ActionLog log;

  void on_release() { log.note('b', state_index()); }
  void after_rules() { log.note('a', state_index()); }

 private:
  bool started() { return start; }
  bool kicked() { return kick; }
  bool stopped() { return stop; }
  void act() { log.note('t', state_index()); }
  void entered_run() { log.note('R', state_index()); }
  void left_run() { log.note('r', state_index()); }
  void left_purge() { log.note('p', state_index()); }
};

inline constexpr Rule<Pump, PumpState> Pump::kTable[4] = {
    {State::Off, State::Run, "start", &Pump::started, &Pump::act},
    {State::Run, State::Run, "kick", &Pump::kicked, &Pump::act},
    {State::Run, State::Purge, "stop", &Pump::stopped, &Pump::act},
    {State::Purge, State::Off, "drained", nullptr, nullptr},
};

inline constexpr StateActions<Pump, PumpState> Pump::kStateActions[2] = {
    {State::Run, &Pump::entered_run, &Pump::left_run},
    {State::Purge, nullptr, &Pump::left_purge},
};

// Records faults raised while installed.
struct FaultRecorder {
  static inline uint32_t count = 0;
  static inline Fault last = Fault::Check;
  static inline uint16_t last_b = 0;
  static void handler(Fault f, uint16_t, uint16_t b) {
    ++count;
    last = f;
    last_b = b;
  }
  FaultRecorder() : previous(set_fault_handler(&handler)) { count = 0; }
  ~FaultRecorder() { set_fault_handler(previous); }
  FaultHandler previous;
};

}  // namespace ugv::rt::test
