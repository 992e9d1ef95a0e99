// Node declarations (runtime/node.hpp): the compile-time checks of a slot and
// channel table, and the delays the runtime derives from them.
#include "runtime/node.hpp"

#include "tests/portable/ugv_test.hpp"

using namespace ugv;

namespace {

enum class OneState : uint8_t { Run };

// Publishes its release count.
class Counter final : public rt::PolledMachine<Counter, OneState> {
 public:
  using State = OneState;
  static constexpr const char* kName = "test.node_counter";
  static constexpr const char* kStateNames[] = {"Run"};
  static const rt::Rule<Counter, State> kTable[1];
  static constexpr bool kTestOnly = true;
  Counter() : PolledMachine("counter", State::Run) {}
  void on_release() { count.write(current_release().tick, ++n_); }
  rt::Out<int32_t> count;

 private:
  int32_t n_ = 0;
};
inline constexpr rt::Rule<Counter, OneState> Counter::kTable[1] = {{State::Run, State::Run, "tick", nullptr, nullptr}};

// Reads two values and remembers what it saw at its last release.
class Reader final : public rt::PolledMachine<Reader, OneState> {
 public:
  using State = OneState;
  static constexpr const char* kName = "test.node_reader";
  static constexpr const char* kStateNames[] = {"Run"};
  static const rt::Rule<Reader, State> kTable[1];
  static constexpr bool kTestOnly = true;
  Reader() : PolledMachine("reader", State::Run) {}
  void on_release() {
    const uint32_t t = current_release().tick;
    seen_a = a.read(t).value;
    seen_b = b.read(t).value;
  }
  rt::In<int32_t> a;
  rt::In<int32_t> b;
  static constexpr auto kInputs = rt::inputs(&Reader::a, &Reader::b);
  int32_t seen_a = 0, seen_b = 0;
};
inline constexpr rt::Rule<Reader, OneState> Reader::kTable[1] = {{State::Run, State::Run, "tick", nullptr, nullptr}};

struct Model {
  int32_t value = 7;
};

class Owner final : public rt::PolledMachine<Owner, OneState> {
 public:
  using State = OneState;
  static constexpr const char* kName = "test.node_owner";
  static constexpr const char* kStateNames[] = {"Run"};
  static const rt::Rule<Owner, State> kTable[1];
  static constexpr bool kTestOnly = true;
  Owner() : PolledMachine("owner", State::Run) {}
  Model model;
  rt::Shares<Model> shared{model};
};
inline constexpr rt::Rule<Owner, OneState> Owner::kTable[1] = {{State::Run, State::Run, "tick", nullptr, nullptr}};

class User final : public rt::PolledMachine<User, OneState> {
 public:
  using State = OneState;
  static constexpr const char* kName = "test.node_user";
  static constexpr const char* kStateNames[] = {"Run"};
  static const rt::Rule<User, State> kTable[1];
  static constexpr bool kTestOnly = true;
  User() : PolledMachine("user", State::Run) {}
  rt::Uses<Model> model;
  static constexpr auto kInputs = rt::inputs(&User::model);
};
inline constexpr rt::Rule<User, OneState> User::kTable[1] = {{State::Run, State::Run, "tick", nullptr, nullptr}};

// A fast counter (every tick), a slow counter (every 10) and a reader of both
// at the middle rate (every 5): one channel holds, the other delays.
struct TestNode {
  explicit TestNode(const rt::SlotDecl (&slots)[3]) : scheduler(slots) {}
  Counter fast, slow;
  Reader reader;
  Owner owner;
  User user;
  rt::Scheduler<3> scheduler;
};
rt::Resident<TestNode> node;

constexpr rt::SlotDecl kSlots[] = {
    {"fast", 1, 0, 10, {&node->fast}},
    {"middle", 5, 0, 10, {&node->reader, &node->owner, &node->user}},
    {"slow", 10, 0, 10, {&node->slow}},
};
constexpr rt::ChannelDecl kChannels[] = {
    rt::wire(node->fast, &Counter::count, node->reader, &Reader::a),
    rt::wire(node->slow, &Counter::count, node->reader, &Reader::b),
    rt::share(node->owner, &Owner::shared, node->user, &User::model),
};
static_assert(rt::valid_node(kSlots, kChannels));

// What valid_node() refuses.
constexpr rt::ChannelDecl kMissingInput[] = {
    rt::wire(node->fast, &Counter::count, node->reader, &Reader::a),
    rt::share(node->owner, &Owner::shared, node->user, &User::model),
};
static_assert(!rt::valid_node(kSlots, kMissingInput), "Reader::b has no writer");
constexpr rt::ChannelDecl kTwoWriters[] = {
    rt::wire(node->fast, &Counter::count, node->reader, &Reader::a),
    rt::wire(node->slow, &Counter::count, node->reader, &Reader::a),
    rt::share(node->owner, &Owner::shared, node->user, &User::model),
};
static_assert(!rt::valid_node(kSlots, kTwoWriters), "Reader::a written twice, b never");
constexpr rt::SlotDecl kWithoutSlow[] = {
    {"fast", 1, 0, 10, {&node->fast}},
    {"middle", 5, 0, 10, {&node->reader, &node->owner, &node->user}},
};
static_assert(!rt::valid_node(kWithoutSlow, kChannels), "the slow counter is in no slot");
constexpr rt::SlotDecl kUserApart[] = {
    {"fast", 1, 0, 10, {&node->fast}},
    {"middle", 5, 0, 10, {&node->reader, &node->owner}},
    {"slow", 10, 0, 10, {&node->slow, &node->user}},
};
static_assert(!rt::valid_node(kUserApart, kChannels), "a shared model read from another slot");

}  // namespace

UGV_TEST(NodeDeclaration, DelaysFollowTheSlots) {
  TestNode& n = node.start(kSlots);
  rt::bind_channels(kSlots, kChannels);
  UGV_EXPECT_EQ(n.reader.a.delay_ticks(), 0u);   // fast -> middle: hold
  UGV_EXPECT_EQ(n.reader.b.delay_ticks(), 10u);  // slow -> middle: unit delay
  n.scheduler.start(0);
  for (uint32_t t = 0; t <= 10; ++t) n.scheduler.run_tick(t);
  // Tick 10: the fast counter's 11th value is visible at once; the slow one's
  // second (written at tick 10) only from tick 20, so the reader sees its first.
  UGV_EXPECT_EQ(n.reader.seen_a, 11);
  UGV_EXPECT_EQ(n.reader.seen_b, 1);
  for (uint32_t t = 11; t <= 20; ++t) n.scheduler.run_tick(t);
  UGV_EXPECT_EQ(n.reader.seen_b, 2);
  UGV_EXPECT_EQ(n.user.model.model().value, 7);
}

UGV_TEST(NodeDeclaration, RestartBuildsAfresh) {
  node.start(kSlots);
  rt::bind_channels(kSlots, kChannels);
  node->scheduler.start(0);
  for (uint32_t t = 0; t < 30; ++t) node->scheduler.run_tick(t);
  UGV_EXPECT_TRUE(node->reader.seen_a > 0);
  TestNode& n = node.start(kSlots);
  UGV_EXPECT_EQ(n.reader.seen_a, 0);
  UGV_EXPECT_FALSE(n.reader.a.bound());  // a fresh object: bound again by the node
  rt::bind_channels(kSlots, kChannels);
  UGV_EXPECT_TRUE(n.reader.a.bound());
}
