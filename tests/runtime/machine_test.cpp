#include "runtime/machine.hpp"

#include "runtime/ring.hpp"
#include "tests/portable/ugv_test.hpp"
#include "tests/runtime/test_machines.hpp"

using namespace ugv::rt;
using test::Door;
using test::FaultRecorder;
using test::Ladder;
using test::Pump;
using test::Toggle;

UGV_TEST(Machine, EventFedFollowsDeclaredEdges) {
  Toggle t;
  UGV_EXPECT_TRUE(t.state() == Toggle::State::A);
  const uint8_t items[] = {'b', 'c', 'a', 's'};
  for (uint8_t c : items) t.feed(c);
  UGV_EXPECT_TRUE(t.state() == Toggle::State::A);
  UGV_EXPECT_EQ(t.transitions_fired(), 4u);
  UGV_EXPECT_EQ(t.last_edge(), static_cast<uint8_t>(Toggle::E::aa));
  for (uint8_t e = 0; e < 4; ++e) UGV_EXPECT_TRUE(Toggle::type_record().was_taken(e));
}

UGV_TEST(Machine, UndeclaredChangeIsRefusedAndRaised) {
  FaultRecorder faults;
  Toggle t;
  t.feed('X');  // B->C asked for while in A
  UGV_EXPECT_TRUE(t.state() == Toggle::State::A);
  UGV_EXPECT_EQ(t.transitions_refused(), 1u);
  UGV_EXPECT_EQ(FaultRecorder::count, 1u);
  UGV_EXPECT_TRUE(FaultRecorder::last == Fault::IllegalTransition);
  UGV_EXPECT_EQ(FaultRecorder::last_b, static_cast<uint16_t>(Toggle::E::bc));
}

UGV_TEST(Machine, OneTransitionPerEvaluation) {
  FaultRecorder faults;
  Toggle t;
  t.feed('D');  // A->B then B->C in one item: the second is refused
  UGV_EXPECT_TRUE(t.state() == Toggle::State::B);
  UGV_EXPECT_EQ(t.transitions_fired(), 1u);
  UGV_EXPECT_EQ(t.transitions_refused(), 1u);
  t.feed('c');  // the next item may move on
  UGV_EXPECT_TRUE(t.state() == Toggle::State::C);
}

UGV_TEST(Machine, PolledFirstTrueRuleWinsOncePerRelease) {
  Ladder m;
  m.step(1);  // both Low rules hold: the first (low_mid) fires, and only it
  UGV_EXPECT_TRUE(m.state() == Ladder::State::Mid);
  UGV_EXPECT_EQ(m.actions, 1u);
  UGV_EXPECT_EQ(m.transitions_fired(), 1u);
  m.go_high = false;
  m.step(2);  // condition false: stays
  UGV_EXPECT_TRUE(m.state() == Ladder::State::Mid);
  m.go_high = true;
  m.step(3);
  UGV_EXPECT_TRUE(m.state() == Ladder::State::High);
  m.step(4);  // unconditional rule
  UGV_EXPECT_TRUE(m.state() == Ladder::State::Low);
  UGV_EXPECT_EQ(m.releases, 4u);
  UGV_EXPECT_EQ(m.transitions_fired(), 3u);
  UGV_EXPECT_FALSE(Ladder::type_record().was_taken(1));  // low_high is shadowed
}

UGV_TEST(Machine, EventFedDrainsAtMostItsBudgetPerRelease) {
  Ring<uint8_t, 32> inbox;
  Toggle t;
  t.set_inbox(&inbox, 8);
  for (int i = 0; i < 20; ++i) inbox.push('z');  // no-op items
  t.release(Release{1, 1, 0});
  UGV_EXPECT_EQ(inbox.size(), 12u);
  UGV_EXPECT_EQ(t.budget_exhausted(), 1u);
  t.release(Release{2, 1, 0});
  t.release(Release{3, 1, 0});
  UGV_EXPECT_EQ(inbox.size(), 0u);
  UGV_EXPECT_EQ(t.items_evaluated(), 20u);
  UGV_EXPECT_EQ(t.budget_exhausted(), 2u);  // 8, 8, then 4 (< budget)
}

UGV_TEST(Machine, TypeRecordDescribesTheTable) {
  const MachineType& type = Toggle::type_record();
  UGV_EXPECT_EQ(type.state_count, 3);
  UGV_EXPECT_EQ(type.edge_count, 4);
  UGV_EXPECT_FALSE(type.counts_for_coverage);
  const EdgeInfo e = type.edge(2);
  UGV_EXPECT_EQ(e.from, 2);
  UGV_EXPECT_EQ(e.to, 0);
  UGV_EXPECT_EQ(e.name[0], 'c');
  bool listed = false;
  for (const MachineType* t = first_machine_type(); t != nullptr; t = t->next) listed |= (t == &type);
  UGV_EXPECT_TRUE(listed);
}

namespace {
constexpr uint8_t kClosed = static_cast<uint8_t>(Door::State::Closed);
constexpr uint8_t kOpen = static_cast<uint8_t>(Door::State::Open);
constexpr uint8_t kOff = static_cast<uint8_t>(Pump::State::Off);
constexpr uint8_t kRun = static_cast<uint8_t>(Pump::State::Run);
constexpr uint8_t kPurge = static_cast<uint8_t>(Pump::State::Purge);
}  // namespace

UGV_TEST(Machine, EventFedRunsExitThenEntryAroundTheChange) {
  Door d;
  d.feed('o');  // Closed (no actions) -> Open
  UGV_EXPECT_TRUE(d.log.took("tO"));
  d.feed('c');  // Open -> Closed: exit of Open only
  UGV_EXPECT_EQ(d.log.what[1], 'o');
  UGV_EXPECT_EQ(d.log.seen[1], kOpen);  // exit sees the state it leaves
  UGV_EXPECT_TRUE(d.log.took("to"));
  d.feed('o');
  UGV_EXPECT_EQ(d.log.seen[1], kOpen);  // entry sees the state it enters
  d.log.clear();
  d.feed('s');  // Open -> Open: a transition like any other, exit then entry
  UGV_EXPECT_TRUE(d.log.took("toO"));
  UGV_EXPECT_TRUE(d.state() == Door::State::Open);
  d.feed('c');
  d.feed('l');  // Closed -> Locked: entry of Locked only
  UGV_EXPECT_TRUE(d.log.took("totL"));
  d.feed('u');  // Locked has no exit action, Closed no entry
  UGV_EXPECT_TRUE(d.log.took("t"));
  UGV_EXPECT_TRUE(d.state() == Door::State::Closed);
  UGV_EXPECT_EQ(d.transitions_fired(), 7u);
}

UGV_TEST(Machine, RefusedTransitionRunsNoAction) {
  FaultRecorder faults;
  Door d;
  d.feed('X');  // unlock while Closed: undeclared
  UGV_EXPECT_FALSE(d.went);
  UGV_EXPECT_TRUE(d.log.took("t"));
  UGV_EXPECT_EQ(d.transitions_refused(), 1u);
  d.feed('D');  // open, then close in the same item: the second is refused
  UGV_EXPECT_TRUE(d.log.took("tOt"));
  UGV_EXPECT_FALSE(d.went);
  UGV_EXPECT_TRUE(d.state() == Door::State::Open);
  UGV_EXPECT_EQ(d.transitions_refused(), 2u);
  UGV_EXPECT_EQ(FaultRecorder::count, 2u);
}

UGV_TEST(Machine, ActionsNeitherAddNorHideEdges) {
  Door::type_record().reset_coverage();
  Door d;
  UGV_EXPECT_EQ(Door::type_record().edge_count, 5);
  const uint8_t items[] = {'o', 's', 'c', 'l'};
  for (uint8_t c : items) d.feed(c);
  UGV_EXPECT_EQ(Door::type_record().taken_count(), 4);  // one per transition taken
  UGV_EXPECT_FALSE(Door::type_record().was_taken(static_cast<uint8_t>(Door::E::unlock)));
  UGV_EXPECT_EQ(d.last_edge(), static_cast<uint8_t>(Door::E::lock));
  d.feed('u');
  UGV_EXPECT_EQ(Door::type_record().taken_count(), 5);
}

UGV_TEST(Machine, PolledRunsExitThenActionThenEntryThenAfterRules) {
  Pump p;
  p.step(1);  // no rule holds: no action, after_rules still runs
  UGV_EXPECT_TRUE(p.log.took("ba"));
  p.start = true;
  p.step(2);  // Off (no actions) -> Run
  UGV_EXPECT_EQ(p.log.seen[1], kOff);  // the rule's action before the change
  UGV_EXPECT_EQ(p.log.seen[2], kRun);
  UGV_EXPECT_EQ(p.log.seen[3], kRun);  // after_rules in the state entered
  UGV_EXPECT_TRUE(p.log.took("btRa"));
  p.kick = true;
  p.step(3);  // Run -> Run: exit, action, entry
  UGV_EXPECT_EQ(p.log.seen[1], kRun);
  UGV_EXPECT_TRUE(p.log.took("brtRa"));
  p.kick = false;
  p.stop = true;
  p.step(4);  // Run -> Purge: exit of Run, no entry of Purge
  UGV_EXPECT_EQ(p.log.seen[1], kRun);
  UGV_EXPECT_EQ(p.log.seen[2], kRun);
  UGV_EXPECT_EQ(p.log.seen[3], kPurge);
  UGV_EXPECT_TRUE(p.log.took("brta"));
  p.step(5);  // Purge -> Off (no rule action): exit of Purge only
  UGV_EXPECT_EQ(p.log.seen[1], kPurge);
  UGV_EXPECT_TRUE(p.log.took("bpa"));
  UGV_EXPECT_TRUE(p.state() == Pump::State::Off);
  UGV_EXPECT_EQ(p.transitions_fired(), 4u);
}

UGV_TEST(Machine, InitialStateIsNotEntered) {
  Door d;
  Pump p;
  UGV_EXPECT_EQ(d.log.n, 0);
  UGV_EXPECT_EQ(p.log.n, 0);
  UGV_EXPECT_EQ(d.state_index(), kClosed);
}
