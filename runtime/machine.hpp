#pragma once
// Machines: finite-state machines whose transitions are declared as data.
//
//   MachineBase                      what the scheduler sees: release(), ids, counters
//     └ MachineCore<D, State>        state, the type record (coverage), checked fire()
//         ├ PolledMachine<D, State>  IsoMax style: rules {from, to, name, when, then};
//         │                          per release the first rule leaving the current
//         │                          state whose `when` holds fires; at most one.
//         └ EventMachine<D, State, Edge, Item>
//                                    one input item per evaluation (on_item), drained
//                                    from an Inbox up to a per-release budget; the
//                                    machine changes state only through go(Edge::x),
//                                    checked against its table {id, from, to, name}.
//
// A machine class provides:
//   static constexpr const char* kName;             type name (reports, logs)
//   static constexpr const char* kStateNames[];     one per State, in order
//   static constexpr ... kTable[];                  Rule<> or Edge<> entries
//   (optional) static constexpr ... kStateActions[];     StateActions<> entries
//   (optional) static constexpr bool kTestOnly = true;   excluded from the coverage gate
// and, in exactly one .cpp of its component, UGV_REGISTER_MACHINE(Type) so that the
// machine is known to the coverage report even if nothing ever constructs it.
//
// Entry and exit actions. kStateActions lists the states that have any, at most
// once each, in any order: {state, on_entry, on_exit}, either may be null. They
// run only as part of a declared transition that fires, in this order:
//
//   exit(from) → then → (the state becomes `to`, the edge is counted) → entry(to)
//
// so exit sees the state it leaves and entry the state it enters, and an action
// of the transition (a Rule's `then`, or what an event machine does before
// go()) runs between the two: it may set up what the entry action reads. A
// transition from a state to itself is a transition like any other: exit and
// entry run. A refused transition (undeclared, or a second one in the same
// evaluation) runs neither; the initial state is not entered at construction
// (the constructor sets up what its entry action would). The actions change no
// state themselves (a go() inside one is refused as a second transition in the
// evaluation), so they create and hide no edge: coverage counts the declared
// transitions exactly as without them. A machine without kStateActions compiles
// to the same code as if the mechanism did not exist.
//
// PolledMachine also calls D::after_rules() after its rules at every release
// (work done in every state, for the state the rules have left the machine in:
// an output computed from the state entered in the same release).
#include <cstddef>
#include <cstdint>
#include <utility>

#include "runtime/clock.hpp"
#include "runtime/fault.hpp"
#include "runtime/trace.hpp"

namespace ugv::rt {

inline constexpr uint8_t kNoSlot = 0xFF;
inline constexpr uint8_t kNoTraceId = 0xFF;
inline constexpr uint8_t kNoEdge = 0xFF;
inline constexpr size_t kMaxEdges = 64;

// What a slot release tells the machines it runs.
struct Release {
  uint32_t tick = 0;          // logical base tick of this release
  uint32_t period_ticks = 1;  // the slot's period in base ticks
  uint8_t slot = kNoSlot;     // the slot's index in the node's table
  uint32_t start_us = 0;      // the clock when the slot started (scheduler releases)
};

// A transition of an event-fed machine. `id` repeats the entry's own index so
// that the table and the Edge enum cannot drift apart (checked at compile time).
template <class S, class E>
struct Edge {
  E id;
  S from;
  S to;
  const char* name;
};

// A transition of a polled machine with its condition and action (IsoMax:
// IN-STATE from CONDITION when CAUSES then THEN-STATE to).
template <class D, class S>
struct Rule {
  S from;
  S to;
  const char* name;
  bool (D::*when)();
  void (D::*then)();
};

// What a machine does on entering and on leaving a state (see the header).
template <class D, class S>
struct StateActions {
  S state;
  void (D::*on_entry)();
  void (D::*on_exit)();
};

struct EdgeInfo {
  uint8_t from;
  uint8_t to;
  const char* name;
};

// One record per machine type, linked at static initialisation: the declaration
// and which edges any instance has taken in this program (coverage).
struct MachineType {
  MachineType(const char* name, const char* const* state_names, uint8_t state_count,
              uint8_t edge_count, EdgeInfo (*edge)(uint8_t), bool counts_for_coverage);

  const char* name;
  const char* const* state_names;
  uint8_t state_count;
  uint8_t edge_count;
  EdgeInfo (*edge)(uint8_t index);
  bool counts_for_coverage;
  uint64_t taken = 0;
  MachineType* next = nullptr;

  bool was_taken(uint8_t edge_index) const { return (taken >> edge_index) & 1u; }
  uint8_t taken_count() const;
  void reset_coverage() { taken = 0; }
};

// The first registered machine type (then follow ->next).
MachineType* first_machine_type();

class MachineBase {
 public:
  MachineBase(const MachineBase&) = delete;
  MachineBase& operator=(const MachineBase&) = delete;

  // Called by the scheduler once per release of the machine's slot.
  virtual void release(const Release& r) = 0;

  const MachineType& type() const { return *type_; }
  const char* instance_name() const { return instance_name_; }
  uint8_t state_index() const { return state_; }
  const char* state_name() const { return type_->state_names[state_]; }
  uint8_t trace_id() const { return trace_id_; }
  void set_trace_id(uint8_t id) { trace_id_ = id; }
  uint32_t transitions_fired() const { return fired_count_; }
  uint32_t transitions_refused() const { return refused_count_; }
  // The edge fired by the most recent evaluation, or kNoEdge.
  uint8_t last_edge() const { return last_edge_; }
  // The tick of the release under way (or the last one): for code a machine
  // calls back during its release (CAN receive handlers).
  uint32_t release_tick() const { return release_.tick; }

 protected:
  MachineBase(MachineType& type, const char* instance_name, uint8_t initial_state)
      : type_(&type),
        instance_name_(instance_name != nullptr ? instance_name : type.name),
        state_(initial_state) {}
  ~MachineBase() = default;  // not virtual: machines are never deleted through a base

  // The one place where a state changes. Refuses (and raises IllegalTransition)
  // if the edge does not leave the current state or a second edge fires in the
  // same evaluation (one transition per evaluation).
  bool fire(uint8_t edge_index, uint8_t from, uint8_t to);
  // Whether fire() would take an edge from `from` now (the same test, asked first
  // so that a refused transition runs no exit action).
  bool may_fire(uint8_t from) const { return from == state_ && evaluation_edge_ == kNoEdge; }

  void begin_release(const Release& r) {
    release_ = r;
#if UGV_TRACE
    // A slot's machines share the clock read the scheduler makes at the slot's
    // start (a read per machine release is a share of a small core's time);
    // a machine released on its own reads it.
    release_start_us_ = r.slot == kNoSlot ? clock_us() : r.start_us;
#endif
  }
  const Release& current_release() const { return release_; }

  // Runs one evaluation and traces the transition it fired. The clock is read
  // once per slot and once per transition, never per input item, so tracing
  // costs a byte-fed parser nothing on the bytes that change no state. The
  // recorded duration is the time from the release's start to the transition.
  template <class F>
  void evaluate(F&& body) {
    evaluation_edge_ = kNoEdge;
    body();
#if UGV_TRACE
    if (evaluation_edge_ != kNoEdge) {
      trace_transition(release_.tick, release_.slot, trace_id_, evaluation_edge_,
                       clock_us() - release_start_us_);
    }
#endif
  }

 private:
  MachineType* type_;
  const char* instance_name_;
  uint8_t state_;
  uint8_t trace_id_ = kNoTraceId;
  uint8_t evaluation_edge_ = kNoEdge;
  uint8_t last_edge_ = kNoEdge;
  uint32_t fired_count_ = 0;
  uint32_t refused_count_ = 0;
  Release release_{};
#if UGV_TRACE
  uint32_t release_start_us_ = 0;
#endif
};

namespace detail {
template <class T, size_t N>
constexpr size_t count_of(const T (&)[N]) {
  return N;
}

template <class Table>
constexpr bool edges_in_order(const Table& table) {
  for (size_t i = 0; i < count_of(table); ++i) {
    if (static_cast<size_t>(table[i].id) != i) return false;
  }
  return true;
}

template <class Table, size_t NStates>
constexpr bool edges_valid(const Table& table, const char* const (&)[NStates]) {
  for (size_t i = 0; i < count_of(table); ++i) {
    if (static_cast<size_t>(table[i].from) >= NStates) return false;
    if (static_cast<size_t>(table[i].to) >= NStates) return false;
    if (table[i].name == nullptr) return false;
    for (size_t j = 0; j < i; ++j) {
      // Names identify edges in reports and logs.
      const char* a = table[i].name;
      const char* b = table[j].name;
      size_t k = 0;
      while (a[k] != '\0' && a[k] == b[k]) ++k;
      if (a[k] == b[k]) return false;
    }
  }
  return count_of(table) <= kMaxEdges;
}

template <class Table, size_t NStates>
constexpr bool state_actions_valid(const Table& table, const char* const (&)[NStates]) {
  for (size_t i = 0; i < count_of(table); ++i) {
    if (static_cast<size_t>(table[i].state) >= NStates) return false;
    for (size_t j = 0; j < i; ++j) {
      if (table[j].state == table[i].state) return false;
    }
  }
  return true;
}

template <class D>
concept HasStateActions = requires { D::kStateActions; };

template <class D>
constexpr bool test_only(...) {
  return false;
}
template <class D>
constexpr bool test_only(decltype(D::kTestOnly)*) {
  return D::kTestOnly;
}
}  // namespace detail

template <class D, class S>
class MachineCore : public MachineBase {
 public:
  using State = S;

  S state() const { return static_cast<S>(state_index()); }
  static MachineType& type_record() { return s_type; }
  static constexpr size_t edge_count() { return detail::count_of(D::kTable); }

 protected:
  MachineCore(const char* instance_name, S initial)
      : MachineBase(s_type, instance_name, static_cast<uint8_t>(initial)) {
    static_assert(sizeof(S) == 1, "State must be an enum class : uint8_t");
    static_assert(detail::edges_valid(D::kTable, D::kStateNames),
                  "transition table: state out of range, duplicate or missing name, or > 64 edges");
    if constexpr (detail::HasStateActions<D>) {
      static_assert(detail::state_actions_valid(D::kStateActions, D::kStateNames),
                    "state actions: state out of range or listed twice");
    }
  }
  ~MachineCore() = default;

  bool fire_index(size_t i) {
    return fire(static_cast<uint8_t>(i), static_cast<uint8_t>(D::kTable[i].from),
                static_cast<uint8_t>(D::kTable[i].to));
  }

  // The exit (entry) action of state s, if the machine declares one: unrolled
  // from the constant table like the rules, direct calls folded to nothing but
  // the one call when s is a constant. Only with kStateActions.
  // (Templates, so that UGV_REGISTER_MACHINE's explicit instantiation does not
  // make them for a machine without kStateActions; and D is complete only
  // inside member functions, so nothing at class scope asks about them.)
  template <class T = S>
  void exit_action(T s) {
    run_action<false>(static_cast<uint8_t>(s), std::make_index_sequence<detail::count_of(D::kStateActions)>{});
  }
  template <class T = S>
  void entry_action(T s) {
    run_action<true>(static_cast<uint8_t>(s), std::make_index_sequence<detail::count_of(D::kStateActions)>{});
  }

 private:
  template <bool Entry, size_t... I>
  void run_action(uint8_t s, std::index_sequence<I...>) {
    (void)(run_action_if<Entry, I>(s) || ...);
  }
  // (Plain ifs, as in PolledMachine::try_rule.)
  template <bool Entry, size_t I>
  bool run_action_if(uint8_t s) {
    const StateActions<D, S>& a = D::kStateActions[I];
    if (static_cast<uint8_t>(a.state) != s) return false;
    void (D::*action)() = Entry ? a.on_entry : a.on_exit;
    if (action != nullptr) (static_cast<D&>(*this).*action)();
    return true;
  }

  static EdgeInfo edge_info(uint8_t i) {
    return EdgeInfo{static_cast<uint8_t>(D::kTable[i].from), static_cast<uint8_t>(D::kTable[i].to),
                    D::kTable[i].name};
  }

  static inline MachineType s_type{D::kName,
                                   D::kStateNames,
                                   static_cast<uint8_t>(detail::count_of(D::kStateNames)),
                                   static_cast<uint8_t>(detail::count_of(D::kTable)),
                                   &MachineCore::edge_info,
                                   !detail::test_only<D>(nullptr)};
};

// IsoMax-style machine: evaluated once per release.
template <class D, class S>
class PolledMachine : public MachineCore<D, S> {
 public:
  void release(const Release& r) final {
    this->begin_release(r);
    this->evaluate([this] {
      self().on_release();
      fire_first(this->state_index(), std::make_index_sequence<detail::count_of(D::kTable)>{});
      self().after_rules();
    });
  }

  // One release outside a scheduler (tests, tools).
  void step(uint32_t tick = 0) { release(Release{tick, 1, kNoSlot}); }

 protected:
  PolledMachine(const char* instance_name, S initial) : MachineCore<D, S>(instance_name, initial) {}
  ~PolledMachine() = default;
  // Runs at every release before the rules (work done in every state).
  void on_release() {}
  // Runs at every release after the rules, in the state they left the machine in.
  void after_rules() {}

 private:
  D& self() { return static_cast<D&>(*this); }

  // The rules in table order, each one unrolled from the constant table: its
  // state a constant to compare, its condition and action direct calls the
  // compiler may inline. The first rule leaving `now` whose condition holds
  // fires; the rest are not looked at.
  template <size_t... I>
  void fire_first(uint8_t now, std::index_sequence<I...>) {
    (void)(try_rule<I>(now) || ...);
  }
  // (Plain ifs on the table's constants: the optimiser folds them, and GCC 12
  // cannot evaluate a member pointer's comparison as a constant under UBSan.)
  template <size_t I>
  bool try_rule(uint8_t now) {
    const Rule<D, S>& rule = D::kTable[I];
    if (static_cast<uint8_t>(rule.from) != now) return false;
    if (rule.when != nullptr && !(self().*rule.when)()) return false;
    // Never refused: the rule leaves the current state and is the first to fire.
    if constexpr (detail::HasStateActions<D>) this->exit_action(rule.from);
    if (rule.then != nullptr) (self().*rule.then)();
    this->fire_index(I);
    if constexpr (detail::HasStateActions<D>) this->entry_action(rule.to);
    return true;
  }
};

// Where an event-fed machine takes its input from (a Ring, usually).
template <class Item>
class Inbox {
 public:
  virtual bool pop(Item& out) = 0;

 protected:
  ~Inbox() = default;
};

template <class D, class S, class E, class Item>
class EventMachine : public MachineCore<D, S> {
 public:
  using EdgeId = E;

  // Connects the input queue drained at each release, at most `budget` items per
  // release so that a flood cannot capture the processor.
  void set_inbox(Inbox<Item>* inbox, uint16_t budget) {
    inbox_ = inbox;
    budget_ = budget;
  }

  void release(const Release& r) final {
    this->begin_release(r);
    this->evaluate([this] { self().on_release(); });
    if (inbox_ == nullptr) return;
    Item item;
    uint16_t n = 0;
    while (n < budget_ && inbox_->pop(item)) {
      evaluate_item(item);
      ++n;
    }
    if (n == budget_) ++budget_exhausted_;
  }

  // Feeds one item directly (tools, tests, or a node that owns the byte loop).
  void feed(const Item& item) { evaluate_item(item); }

  uint32_t items_evaluated() const { return items_; }
  uint32_t budget_exhausted() const { return budget_exhausted_; }
  uint16_t budget() const { return budget_; }

 protected:
  EventMachine(const char* instance_name, S initial) : MachineCore<D, S>(instance_name, initial) {
    static_assert(detail::edges_in_order(D::kTable), "kTable[i].id must equal i");
  }
  ~EventMachine() = default;

  bool go(E edge) {
    if constexpr (detail::HasStateActions<D>) {
      const Edge<S, E>& e = D::kTable[static_cast<size_t>(edge)];
      // A refused edge (raised by fire_index) runs no action.
      if (!this->may_fire(static_cast<uint8_t>(e.from))) return this->fire_index(static_cast<size_t>(edge));
      this->exit_action(e.from);
      this->fire_index(static_cast<size_t>(edge));
      this->entry_action(e.to);
      return true;
    }
    return this->fire_index(static_cast<size_t>(edge));
  }
  // Runs at every release before the queue is drained, as an evaluation of its
  // own (timeouts and the like may fire one edge here).
  void on_release() {}

 private:
  void evaluate_item(const Item& item) {
    ++items_;
    this->evaluate([this, &item] { self().on_item(item); });
  }
  D& self() { return static_cast<D&>(*this); }

  Inbox<Item>* inbox_ = nullptr;
  uint16_t budget_ = 0;
  uint32_t items_ = 0;
  uint32_t budget_exhausted_ = 0;
};

}  // namespace ugv::rt

// Makes a machine type known to the coverage report even when no instance exists.
#define UGV_REGISTER_MACHINE(Type) \
  template class ::ugv::rt::MachineCore<Type, Type::State>
