// The compass node's PIL image in QEMU, driven in lockstep over the link, against
// the same node code linked into the host: the same NMEA bytes at the same ticks
// give the same CAN frames at the same ticks.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "boards/pil/link.hpp"
#include "boards/pil/pil_params.hpp"
#include "hostsim/pil/qemu_node.hpp"
#include "hostsim/sensors/nmea_format.hpp"
#include "nodes/compass/compass_node.hpp"

namespace plink = ugv::boards::pil;
namespace hp = ugv::hostsim::pil;
namespace compass = ugv::nodes::compass;

namespace {

std::filesystem::path image_dir() {
  if (const char* env = std::getenv("UGV_PIL_IMAGES")) return env;
  return std::filesystem::path(UGV_SOURCE_DIR) / "build/cortex-m3/boards/qemu_mps2_an385";
}

struct TickFrame {
  uint32_t tick;
  uint16_t id;
  std::vector<uint8_t> data;
  bool operator==(const TickFrame&) const = default;
};

// The compass's line: an HDT every 100 ms (38400 baud: 3.84 bytes a ms), one
// corrupted sentence, one HDG with variation.
std::vector<std::string> bytes_per_tick(uint32_t ticks) {
  std::vector<std::string> out(ticks);
  std::string line;
  for (uint32_t t = 0; t < ticks; t += 100) {
    const double heading = 10.0 + 0.37 * t / 100.0;
    std::string s = ugv::hostsim::sensors::nmea::sentence("HEHDT," + ugv::hostsim::sensors::nmea::fixed(heading, 1) + ",T");
    if (t == 500) s[8] ^= 0x01;  // checksum no longer matches
    if (t == 700) s = ugv::hostsim::sensors::nmea::sentence("HCHDG,45.0,,,3.5,E");
    line += s;
  }
  size_t pos = 0;
  for (uint32_t t = 0; t < ticks && pos < line.size(); ++t) {
    const size_t n = (t % 25 == 24) ? 3 : 4;  // 3.84 bytes a ms on average
    out[t] = line.substr(pos, n);
    pos += n;
  }
  return out;
}

std::vector<TickFrame> host_run(uint32_t first, const std::vector<std::string>& input, double variation) {
  static std::vector<TickFrame>* sink = nullptr;
  static uint32_t now = 0;
  std::vector<TickFrame> frames;
  sink = &frames;
  ugv::can::CanPort port{nullptr, [](void*, const ugv::can::CanFrame& f) {
                           sink->push_back({now, f.id, std::vector<uint8_t>(f.data, f.data + f.dlc)});
                           return true;
                         }};
  compass::Config c;
  c.variation_deg = variation;
  compass::start(first, port, c);
  for (uint32_t k = 0; k < input.size(); ++k) {
    for (char ch : input[k]) compass::uart_rx().push(static_cast<uint8_t>(ch));
    now = first + k;
    compass::run_tick(now, now);
  }
  return frames;
}

}  // namespace

TEST(PilQemu, CompassImageInLockstepSendsTheHostNodesFrames) {
  const std::filesystem::path elf = image_dir() / "compass_node_pil.elf";
  if (!std::filesystem::exists(elf)) GTEST_SKIP() << elf << " not built (cmake --build build/cortex-m3)";
  constexpr uint32_t kTicks = 1500;
  constexpr uint32_t kFirst = 7919;
  constexpr double kVariation = -2.25;
  const auto input = bytes_per_tick(kTicks);
  const auto expected = host_run(kFirst, input, kVariation);

  hp::QemuNode node("compass", elf);
  EXPECT_EQ(node.hello().node, 1);
  EXPECT_EQ(node.hello().slot_count, compass::scheduler().slot_count());
  // The board's timer agrees with a loop of known length (resolution 40 instructions).
  EXPECT_NEAR(node.hello().clock_ratio(), 1.0, 60.0 / node.hello().loop_instructions);

  plink::Writer p(plink::ToNode::Param);
  p.u8(static_cast<uint8_t>(plink::CompassParam::VariationDeg)).u8(0).f64(kVariation);
  node.send(p);
  plink::Writer start(plink::ToNode::Start);
  start.u32(kFirst);
  node.send(start);
  node.flush();
  node.collect_until(plink::ToHost::Started);

  std::vector<TickFrame> got;
  constexpr uint16_t kCompassStatusId = 0x501;
  uint32_t status_overruns = 0;
  for (uint32_t k = 0; k < kTicks; ++k) {
    if (!input[k].empty()) {
      plink::Writer b(plink::ToNode::Bytes);
      b.u8(static_cast<uint8_t>(plink::Port::Compass))
          .bytes(reinterpret_cast<const uint8_t*>(input[k].data()), input[k].size());
      node.send(b);
    }
    plink::Writer t(plink::ToNode::Tick);
    t.u32(kFirst + k).u8(3).u8(0);
    node.send(t);
    node.flush();
    for (const hp::Frame& f : node.collect_until(plink::ToHost::TickDone)) {
      if (!f.is(plink::ToHost::CanTx)) continue;
      plink::Reader r = f.reader();
      TickFrame tf{kFirst + k, r.u16(), {}};
      const uint8_t dlc = r.u8();
      for (uint8_t i = 0; i < dlc; ++i) tf.data.push_back(r.u8());
      got.push_back(tf);
    }
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_GE(expected.size(), 15u + 14u);  // headings, heartbeats, status frames
  EXPECT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size() && i < expected.size(); ++i) {
    EXPECT_EQ(got[i].tick, expected[i].tick) << "frame " << i;
    EXPECT_EQ(got[i].id, expected[i].id) << "frame " << i;
    if (got[i].id == kCompassStatusId && got[i].data.size() == 8 && expected[i].data.size() == 8) {
      // slot_overruns (bytes 6-7) is what the target measured against the slot
      // budgets; the host run's clock is another. The other counters agree.
      EXPECT_TRUE(std::equal(got[i].data.begin(), got[i].data.begin() + 6, expected[i].data.begin())) << "frame " << i;
      status_overruns = static_cast<uint32_t>(got[i].data[6] | (got[i].data[7] << 8));
    } else {
      EXPECT_EQ(got[i].data, expected[i].data) << "frame " << i << " id " << got[i].id;
    }
  }

  plink::Writer rep(plink::ToNode::Report);
  node.send(rep);
  node.flush();
  int slots = 0;
  uint32_t target_overruns = 0;
  std::string status;
  uint32_t link_dropped = 1;
  for (const hp::Frame& f : node.collect_until(plink::ToHost::ReportDone)) {
    plink::Reader r = f.reader();
    if (f.is(plink::ToHost::SlotStats)) {
      const uint8_t slot = r.u8();
      const uint32_t runs = r.u32();
      r.u32();  // min
      r.u32();  // max
      r.u64();  // total
      target_overruns += r.u32();
      if (slot == 0) {
        EXPECT_EQ(runs, kTicks);  // the uart slot runs every tick
      }
      ++slots;
    } else if (f.is(plink::ToHost::Text)) {
      status.append(f.payload.begin(), f.payload.end());
    } else if (f.is(plink::ToHost::ReportDone)) {
      link_dropped = r.u32();
      EXPECT_EQ(r.u32(), 0u);  // no sequence gaps
    }
  }
  EXPECT_EQ(slots, compass::scheduler().slot_count());
  // The last status frame (1 s before the end) counted at most what the report does.
  EXPECT_LE(status_overruns, target_overruns);
  EXPECT_EQ(link_dropped, 0u);
  EXPECT_EQ(node.link_stats().dropped(), 0u);
  EXPECT_EQ(node.link_stats().seq_gaps, 0u);
  EXPECT_NE(status.find("rejected"), std::string::npos) << status;
}
