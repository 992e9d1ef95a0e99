// Logs of one bus from several nodes: agreement, and each way of disagreeing.
#include "tools/bench/bus_agreement.hpp"

#include <gtest/gtest.h>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using namespace ugv::tools::bench;
namespace can = ugv::can;

namespace {

constexpr int64_t kMs = 1'000'000;

can::CanFrame frame(uint16_t id, uint8_t seq) {
  can::CanFrame f = can::make_frame(can::message(id));
  f.data[0] = seq;
  f.data[f.dlc - 1] = static_cast<uint8_t>(seq * 7);
  return f;
}

void add(Recording& r, int64_t t_ns, const can::CanFrame& f) {
  r.t_ns.push_back(t_ns);
  r.frames.push_back(f);
}

// master sends heartbeats (for the sensor nodes) and duties (for the plant);
// compass sends headings and its status (for the master); the plant takes
// everything.
struct Bus {
  Recording master{"m.log", "master", {}, {}}, compass{"c.log", "compass", {}, {}}, plant{"p.log", "plant", {}, {}};
  Bus() {
    for (int i = 0; i < 100; ++i) {
      const int64_t t = i * 10 * kMs;
      const can::CanFrame beat = frame(can::id::master_heartbeat, static_cast<uint8_t>(i));
      const can::CanFrame duty = frame(can::id::plant_pwm, static_cast<uint8_t>(i));
      const can::CanFrame heading = frame(can::id::compass_heading, static_cast<uint8_t>(i));
      const can::CanFrame status = frame(can::id::compass_status, static_cast<uint8_t>(i));
      add(master, t, beat);
      add(master, t, duty);
      add(master, t + 1, heading);
      add(master, t + 1, status);
      add(compass, t, heading);
      add(compass, t, status);
      add(compass, t + 1, beat);
      add(plant, t + 1, beat);
      add(plant, t + 1, duty);
      add(plant, t + 2, heading);
      add(plant, t + 2, status);
    }
  }
};

const PairAgreement* find(const std::vector<PairAgreement>& v, const std::string& from, const std::string& to) {
  for (const auto& p : v) {
    if (p.sender == from && p.receiver == to) return &p;
  }
  return nullptr;
}

}  // namespace

TEST(BusAgreement, LogsOfOneBusAgree) {
  Bus b;
  const auto pairs = check_agreement({b.master, b.compass, b.plant});
  for (const auto& p : pairs) EXPECT_TRUE(p.agree) << p.sender << " -> " << p.receiver << ": " << p.problem;
  const PairAgreement* mc = find(pairs, "master", "compass");
  ASSERT_NE(mc, nullptr);
  EXPECT_EQ(mc->sent, 100u) << "only the heartbeats reach the compass";
  const PairAgreement* cp = find(pairs, "compass", "plant");
  ASSERT_NE(cp, nullptr);
  EXPECT_EQ(cp->sent, 200u);
  EXPECT_EQ(find(pairs, "compass", "master")->sent, 200u);
  EXPECT_EQ(find(pairs, "plant", "master"), nullptr) << "the plant sent nothing";
}

TEST(BusAgreement, ALostFrameIsFound) {
  Bus b;
  b.master.frames.erase(b.master.frames.begin() + 4 * 50 + 2);  // a heading in the middle
  b.master.t_ns.erase(b.master.t_ns.begin() + 4 * 50 + 2);
  const auto pairs = check_agreement({b.master, b.compass});
  const PairAgreement* p = find(pairs, "compass", "master");
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->agree);
  EXPECT_NE(p->problem.find("after 100 equal frames"), std::string::npos) << p->problem;
}

TEST(BusAgreement, ChangedBytesAndOrderAreFound) {
  Bus b;
  b.plant.frames[9].data[0] ^= 1;  // a duty changed on its way
  auto pairs = check_agreement({b.master, b.plant});
  EXPECT_FALSE(find(pairs, "master", "plant")->agree);
  Bus c;
  std::swap(c.plant.frames[0], c.plant.frames[4]);  // two heartbeats out of order
  pairs = check_agreement({c.master, c.plant});
  EXPECT_FALSE(find(pairs, "master", "plant")->agree);
}

TEST(BusAgreement, FramesMissingWhileBothRecordedAreFound) {
  Bus b;
  // The master's log lacks the compass's frames after 0.5 s, though it goes on
  // recording to the end.
  Recording m{"m.log", "master", {}, {}};
  for (size_t i = 0; i < b.master.frames.size(); ++i) {
    const bool from_compass = b.master.frames[i].id == can::id::compass_heading ||
                              b.master.frames[i].id == can::id::compass_status;
    if (from_compass && b.master.t_ns[i] > 500 * kMs) continue;
    add(m, b.master.t_ns[i], b.master.frames[i]);
  }
  const auto pairs = check_agreement({m, b.compass});
  const PairAgreement* p = find(pairs, "compass", "master");
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->agree);
  EXPECT_NE(p->problem.find("at the end"), std::string::npos) << p->problem;
  // A receiver that started late sees a contiguous run: that agrees.
  Recording late{"m.log", "master", {}, {}};
  for (size_t i = 0; i < b.master.frames.size(); ++i) {
    if (b.master.t_ns[i] >= 300 * kMs) add(late, b.master.t_ns[i], b.master.frames[i]);
  }
  EXPECT_TRUE(find(check_agreement({late, b.compass}), "compass", "master")->agree);
}
