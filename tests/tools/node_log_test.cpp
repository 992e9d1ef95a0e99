// The node log's header: written, read back, and refused when malformed; the
// clock it records maps kernel stamps to the node's ticks.
#include "tools/bench/node_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "hostsim/bus/candump.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using namespace ugv::tools::bench;

namespace {
std::string temp(const std::string& name) {
  return ::testing::TempDir() + "ugv_node_log_" + std::to_string(getpid()) + "_" + name;
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST(NodeLog, HeaderAndFramesReadBack) {
  NodeLogHeader h;
  h.node = "master";
  h.interface = "vcan0";
  h.clock.first_tick = 4294967000u;
  h.clock.epoch_us = 1702512345123456;
  h.clock.time_scale = 2.5;
  h.clock.tick_us = 1000;
  h.vehicle = "/some dir/100% tank.json";
  h.scenario = "/some dir/thesis-obstacle-1.json";
  const std::string path = temp("a.log");
  {
    NodeLog log(path, h);
    ugv::can::CanFrame f = ugv::can::make_frame(ugv::can::message(ugv::can::id::plant_encoders));
    f.data[0] = 0xAB;
    log.write(f, 1702512345123456789);
    log.flush();
    EXPECT_EQ(log.lines(), 1u);
  }
  const auto back = read_header(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->node, "master");
  EXPECT_EQ(back->interface, "vcan0");
  EXPECT_EQ(back->clock.first_tick, h.clock.first_tick);
  EXPECT_EQ(back->clock.epoch_us, h.clock.epoch_us);
  EXPECT_EQ(back->clock.time_scale, 2.5);
  EXPECT_EQ(back->vehicle, h.vehicle);
  EXPECT_EQ(back->scenario, h.scenario);
  // The frames read as any candump log (the header is a comment).
  const auto records = ugv::hostsim::bus::read_candump_file(path);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].frame.id, ugv::can::id::plant_encoders);
  EXPECT_EQ(records[0].t_ns, 1702512345123456000);
  EXPECT_EQ(records[0].channel, "vcan0");
}

TEST(NodeLog, AFileWithoutHeaderHasNoneAndABadHeaderIsNamed) {
  const std::string plain = temp("plain.log");
  write_text(plain, "(0000000001.000000) can0 123#11\n");
  EXPECT_FALSE(read_header(plain).has_value());
  const std::string bad = temp("bad.log");
  write_text(bad, "# ugv node master on vcan0: first_tick=1 epoch_us=x time_scale=1 tick_us=1000\n");
  try {
    read_header(bad);
    FAIL() << "read a bad header";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("epoch_us"), std::string::npos) << e.what();
  }
  write_text(bad, "# ugv node master on vcan0: first_tick=1 time_scale=1 tick_us=1000\n");
  EXPECT_THROW(read_header(bad), std::runtime_error);
  write_text(bad, "# ugv node master on vcan0: first_tick=1 epoch_us=0 time_scale=1 tick_us=1000 vehicle=a%2\n");
  EXPECT_THROW(read_header(bad), std::runtime_error);
  EXPECT_THROW(read_header(temp("missing.log")), std::runtime_error);
}

// A stamp maps to node time scaled by K, and a frame is due before the first
// tick starting at or after it.
TEST(NodeLog, NodeClockOfStamps) {
  ugv::boards::host::NodeClock c{100, 5'000'000, 2.0, 1000};
  EXPECT_EQ(c.node_us(5'000'000), 100'000u);
  EXPECT_EQ(c.node_us(5'000'250), 100'500u);  // 250 us of wall time, 500 us of node time
  EXPECT_EQ(c.node_us(5'000'499), 100'998u);
  EXPECT_TRUE(c.due_by(100'000, 100));
  EXPECT_FALSE(c.due_by(100'001, 100));
  EXPECT_TRUE(c.due_by(100'001, 101));
  // Across the wrap of the node's microsecond clock.
  ugv::boards::host::NodeClock w{4294967, 0, 1.0, 1000};
  EXPECT_EQ(w.node_us(1000), static_cast<uint32_t>(4294967u * 1000u + 1000u));
  EXPECT_TRUE(w.due_by(w.node_us(1000), 4294968u));
}
