// The simulated URG-04LX's bit rate as the SCIP driver relies on it: SS
// replies at the old rate and the sensor answers at the new one from then on,
// RS replies at the present rate and returns to the power-on rate, and the
// rate each byte went out at is reported with it (for line models whose
// receiver may be at another rate).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "hostsim/sensors/lrf.hpp"
#include "tests/hostsim/hostsim_test_support.hpp"

namespace s = ugv::hostsim::sensors;
namespace w = ugv::hostsim::world;
using ugv::hostsim::test::ScriptedWorld;

namespace {

constexpr int64_t kMs = 1'000'000;

struct Line {
  ScriptedWorld world;
  std::unique_ptr<s::Urg04lx> lrf;
  std::string bytes;
  std::vector<uint32_t> bauds;
  int64_t t_ns = 0;

  Line() {
    s::LrfParams p;
    p.boots_in_scip2 = true;
    lrf = std::make_unique<s::Urg04lx>(p, world, w::Rng::stream(1, "lrf"), w::Rng::stream(1, "lrf.fault"));
  }
  void command(const std::string& c) { lrf->receive(c, t_ns); }
  void run_ms(int64_t ms) {
    std::vector<uint8_t> out;
    for (int64_t i = 0; i < ms; ++i) {
      t_ns += kMs;
      out.clear();
      lrf->poll(t_ns, out, bauds);
      bytes.append(out.begin(), out.end());
    }
  }
};

}  // namespace

TEST(HostsimLrfBitrate, SsRepliesAtTheOldRateThenTheSensorIsAtTheNew) {
  Line l;
  l.command("SS750000\n");
  l.run_ms(10);
  EXPECT_EQ(l.bytes, "SS750000\n00P\n\n");
  EXPECT_EQ(l.bauds, std::vector<uint32_t>(l.bytes.size(), 115200));
  EXPECT_EQ(l.lrf->baud(), 750000u);
  l.command("BM\n");
  l.run_ms(10);
  const size_t bm = l.bytes.find("BM\n");
  ASSERT_NE(bm, std::string::npos);
  EXPECT_EQ(l.bytes.substr(bm), "BM\n00P\n\n");
  EXPECT_EQ(std::vector<uint32_t>(l.bauds.begin() + static_cast<std::ptrdiff_t>(bm), l.bauds.end()),
            std::vector<uint32_t>(l.bytes.size() - bm, 750000));
  // Already there: "03", and the rate stays.
  l.command("SS750000\n");
  l.run_ms(10);
  EXPECT_NE(l.bytes.find("SS750000\n03S\n\n"), std::string::npos);
  EXPECT_EQ(l.lrf->baud(), 750000u);
}

TEST(HostsimLrfBitrate, RsRepliesAtThePresentRateThenReturnsToThePowerOnRate) {
  Line l;
  l.command("SS500000\n");
  l.run_ms(10);
  ASSERT_EQ(l.lrf->baud(), 500000u);
  const size_t before = l.bytes.size();
  l.command("RS\n");
  l.run_ms(10);
  EXPECT_EQ(l.bytes.substr(before), "RS\n00P\n\n");
  EXPECT_EQ(std::vector<uint32_t>(l.bauds.begin() + static_cast<std::ptrdiff_t>(before), l.bauds.end()),
            std::vector<uint32_t>(l.bytes.size() - before, 500000));
  EXPECT_EQ(l.lrf->baud(), 115200u);
}

TEST(HostsimLrfBitrate, RatesTheUrg04lxDoesNotHave) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"SS038400", "04"},  // in the protocol for other models, not on the URG-04LX
      {"SS230400", "02"},
      {"SS115200", "03"},
  };
  for (const auto& [cmd, status] : cases) {
    Line l;
    l.command(cmd + "\n");
    l.run_ms(10);
    const auto r = ugv::hostsim::test::parse_scip(l.bytes);
    ASSERT_EQ(r.size(), 1u) << cmd;
    EXPECT_EQ(r[0].status, status) << cmd;
    EXPECT_EQ(l.lrf->baud(), 115200u) << cmd;
  }
}
