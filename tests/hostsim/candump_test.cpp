// candump log files: the exact can-utils line format, a write → read round trip of
// a simulated bus run, and the reader's refusal of every malformed line by number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hostsim/bus/can_bus.hpp"
#include "hostsim/bus/candump.hpp"

namespace b = ugv::hostsim::bus;
namespace can = ugv::can;

namespace {

constexpr int64_t kS = 1'000'000'000;
constexpr int64_t kMs = 1'000'000;

can::CanFrame frame(uint16_t id, std::vector<uint8_t> bytes) {
  can::CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

bool same_frame(const can::CanFrame& x, const can::CanFrame& y) {
  if (x.id != y.id || x.dlc != y.dlc) return false;
  for (int k = 0; k < 8; ++k) {
    if (x.data[k] != y.data[k]) return false;
  }
  return true;
}

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ugv-candump-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

// The error that reading `text` raises; fails the test when it reads cleanly.
b::CandumpError error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    b::read_candump(in);
  } catch (const b::CandumpError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return b::CandumpError(0, "none");
}

const char* const kGood = "(0000000000.001000) can0 100#0102\n";

}  // namespace

TEST(Candump, WritesTheCanUtilsLogFormat) {
  std::ostringstream out;
  b::CandumpWriter w(out);
  w.write(1'500'000'000, frame(0x123, {0x11, 0x22, 0x33, 0x44}));
  w.write(2 * kS + 7000, frame(0x7FF, {}));
  w.write(0, frame(0x010, {0xAB, 0xcd, 0x00, 0x0F, 0xF0, 0x99, 0x5A, 0xA5}));
  EXPECT_EQ(out.str(),
            "(0000000001.500000) can0 123#11223344\n"
            "(0000000002.000007) can0 7FF#\n"
            "(0000000000.000000) can0 010#ABCD000FF0995AA5\n");
  EXPECT_EQ(w.lines_written(), 3u);
}

TEST(Candump, AnEpochOffsetTurnsSimulationTimeIntoWallClockSeconds) {
  std::ostringstream out;
  b::CandumpWriter w(out, "vcan1", 1'700'000'000 * kS);
  w.write(123'456'000, frame(0x123, {0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(out.str(), "(1700000000.123456) vcan1 123#11223344\n");
  std::istringstream in(out.str());
  const auto records = b::read_candump(in, 1'700'000'000 * kS);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].t_ns, 123'456'000);
  EXPECT_EQ(records[0].channel, "vcan1");
}

TEST(Candump, TimeIsTruncatedToTheMicrosecond) {
  EXPECT_EQ(b::format_candump_line(1999, "can0", frame(0x1, {})), "(0000000000.000001) can0 001#");
  EXPECT_EQ(b::format_candump_line(999, "can0", frame(0x1, {})), "(0000000000.000000) can0 001#");
  EXPECT_THROW(b::format_candump_line(-1, "can0", frame(0x1, {})), std::invalid_argument);
  EXPECT_NO_THROW(b::format_candump_line(-kS, "can0", frame(0x1, {}), kS));
}

TEST(Candump, RefusesToWriteWhatTheFormatCannotCarry) {
  can::CanFrame bad = frame(0x100, {});
  bad.id = 0x800;
  EXPECT_THROW(b::format_candump_line(0, "can0", bad), std::invalid_argument);
  EXPECT_THROW(b::format_candump_line(0, "", frame(0x100, {})), std::invalid_argument);
  EXPECT_THROW(b::format_candump_line(0, "can 0", frame(0x100, {})), std::invalid_argument);
}

TEST(Candump, ABusRunRoundTripsFramesAndTimestamps) {
  b::CanBus bus;
  std::ostringstream out;
  b::CandumpWriter writer(out);
  std::vector<b::Delivered> wire;
  bus.set_observer([&](const b::Delivered& d) {
    wire.push_back(d);
    writer.write(d);
  });
  const int a = bus.attach("a", nullptr);
  const int c = bus.attach("c", nullptr);
  for (int ms = 0; ms < 50; ++ms) {
    bus.advance_to(ms * kMs);
    std::vector<uint8_t> bytes;
    for (int k = 0; k < ms % 9; ++k) bytes.push_back(static_cast<uint8_t>(ms * 37 + k * 11));
    ASSERT_TRUE(bus.try_send(a, frame(static_cast<uint16_t>(0x100 + ms), bytes)));
    if (ms % 3 == 0) {
      ASSERT_TRUE(bus.try_send(c, frame(0x7FF, {0xFF})));
    }
  }
  bus.advance_to(50 * kMs);
  ASSERT_EQ(wire.size(), 67u);

  std::istringstream in(out.str());
  const std::vector<b::CandumpRecord> back = b::read_candump(in);
  ASSERT_EQ(back.size(), wire.size());
  for (size_t i = 0; i < wire.size(); ++i) {
    EXPECT_TRUE(same_frame(back[i].frame, wire[i].frame)) << "line " << i + 1;
    // End times at 500 kbit/s are whole 2 us steps, so nothing is lost to truncation.
    EXPECT_EQ(back[i].t_ns, wire[i].end_ns) << "line " << i + 1;
    EXPECT_EQ(back[i].channel, "can0");
  }
}

TEST(Candump, FileRoundTripAndUnopenablePathsNameThePath) {
  const std::string path = (temp_dir() / "run.log").string();
  {
    b::CandumpWriter w(path, "can0");
    w.write(5 * kMs, frame(0x205, {1, 2, 3, 4, 5, 6, 7, 8}));
    w.write(6 * kMs, frame(0x301, {9}));
  }
  const auto records = b::read_candump_file(path);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].t_ns, 5 * kMs);
  EXPECT_TRUE(same_frame(records[0].frame, frame(0x205, {1, 2, 3, 4, 5, 6, 7, 8})));
  EXPECT_TRUE(same_frame(records[1].frame, frame(0x301, {9})));

  const std::string missing = "/nonexistent-ugv-dir/run.log";
  try {
    b::CandumpWriter w(missing);
    ADD_FAILURE() << "opened " << missing;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  try {
    b::read_candump_file(missing);
    ADD_FAILURE() << "read " << missing;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(Candump, ParsesOneLine) {
  const b::CandumpRecord r = b::parse_candump_line("(1700000000.000042) can1 1Ab#00ff10", 1);
  EXPECT_EQ(r.t_ns, 1'700'000'000 * kS + 42'000);
  EXPECT_EQ(r.channel, "can1");
  EXPECT_TRUE(same_frame(r.frame, frame(0x1AB, {0x00, 0xFF, 0x10})));
  EXPECT_EQ(r.frame.time_us, 0u);
  // CRLF files and trailing blanks; any number of seconds digits, as canplayer reads them.
  EXPECT_EQ(b::parse_candump_line("(5.000001) can0 000#\r", 1).t_ns, 5 * kS + 1000);
  EXPECT_EQ(b::parse_candump_line("(0.000000)  can0\t7FF#  ", 1).frame.id, 0x7FF);
}

TEST(Candump, BlankAndCommentLinesAreSkippedButCounted) {
  std::istringstream in(std::string("# recorded on the bench\n\n") + kGood + "   \n" + kGood);
  b::CandumpReader reader(in);
  ASSERT_TRUE(reader.next().has_value());
  EXPECT_EQ(reader.line_no(), 3u);
  ASSERT_TRUE(reader.next().has_value());
  EXPECT_EQ(reader.line_no(), 5u);
  EXPECT_FALSE(reader.next().has_value());
}

TEST(Candump, EachMalformedLineIsRefusedWithItsNumberAndReason) {
  struct Case {
    const char* line;
    const char* reason;
  };
  const Case cases[] = {
      {"0000000000.001000 can0 100#01", "expected '('"},
      {"(.001000) can0 100#01", "seconds"},
      {"(0000000000,001000) can0 100#01", "expected '.'"},
      {"(0000000000.00100) can0 100#01", "exactly 6 decimals"},
      {"(0000000000.0010000) can0 100#01", "exactly 6 decimals"},
      {"(0000000000.001000 can0 100#01", "expected ')'"},
      {"(99999999999999.000000) can0 100#01", "out of range"},
      {"(0000000000.001000)can0 100#01", "space after the timestamp"},
      {"(0000000000.001000)", "missing interface"},
      {"(0000000000.001000) ", "missing interface"},
      {"(0000000000.001000) can0", "missing frame"},
      {"(0000000000.001000) can0 10001", "missing '#'"},
      {"(0000000000.001000) can0 #01", "missing id"},
      {"(0000000000.001000) can0 800#01", "id 0x800 out of range"},
      {"(0000000000.001000) can0 FFF#01", "id 0xFFF out of range"},
      {"(0000000000.001000) can0 10#01", "3 hex digits"},
      {"(0000000000.001000) can0 1G0#01", "not hexadecimal"},
      {"(0000000000.001000) can0 12345678#01", "extended (29-bit) id 12345678 refused"},
      {"(0000000000.001000) can0 100#012", "odd number of hex digits"},
      {"(0000000000.001000) can0 100#0x12", "not hexadecimal"},
      {"(0000000000.001000) can0 100#11.22", "not hexadecimal"},
      {"(0000000000.001000) can0 100#112233445566778899", "more than 8 data bytes (9)"},
      {"(0000000000.001000) can0 100#R", "remote frame"},
      {"(0000000000.001000) can0 100##10011", "CAN FD"},
      {"(0000000000.001000) can0 100#01 T", "unexpected text after the frame"},
  };
  for (const Case& c : cases) {
    // Two good lines and a comment first, so the bad one is line 4.
    const b::CandumpError e = error_of(std::string(kGood) + "# comment\n" + kGood + c.line + "\n" + kGood);
    EXPECT_EQ(e.line_no(), 4u) << c.line;
    const std::string what = e.what();
    EXPECT_NE(what.find("line 4"), std::string::npos) << c.line << " -> " << what;
    EXPECT_NE(what.find(c.reason), std::string::npos) << c.line << " -> " << what;
  }
}

TEST(Candump, AParsedLineThatIsEmptyIsAnError) {
  try {
    b::parse_candump_line("  ", 12);
    ADD_FAILURE() << "no error";
  } catch (const b::CandumpError& e) {
    EXPECT_EQ(e.line_no(), 12u);
    EXPECT_NE(std::string(e.what()).find("candump line 12: empty line"), std::string::npos) << e.what();
  }
}

// Lines written many at a time are the lines written one by one, across
// seconds and calls (the digits of the second are kept between lines).
TEST(Candump, ManyLinesAtATimeAreTheLinesOneByOne) {
  std::vector<b::CandumpFrame> frames;
  for (int i = 0; i < 3000; ++i) {
    can::CanFrame f;
    f.id = static_cast<uint16_t>((i * 613) & 0x7FF);
    f.dlc = static_cast<uint8_t>(i % 9);
    for (int k = 0; k < f.dlc; ++k) f.data[k] = static_cast<uint8_t>(i * 7 + 45 * k);
    frames.push_back({int64_t{i} * 3'999'999 + (i % 5 == 0 ? 999 : 0), f});  // ~12 s, ~250 lines a second
  }
  for (const int64_t offset : {int64_t{0}, int64_t{1'700'000'000} * kS + 999'999'000}) {
    std::ostringstream one, many;
    b::CandumpWriter w1(one, "vcan7", offset), wn(many, "vcan7", offset);
    std::string expected;
    for (const b::CandumpFrame& f : frames) {
      w1.write(f.t_ns, f.frame);
      expected += b::format_candump_line(f.t_ns, "vcan7", f.frame, offset) + "\n";
    }
    wn.write(frames.data(), 1);
    wn.write(frames.data() + 1, 1500);
    wn.write(frames.data() + 1501, frames.size() - 1501);
    EXPECT_EQ(many.str(), one.str());
    EXPECT_EQ(many.str(), expected);
    EXPECT_EQ(wn.lines_written(), frames.size());
  }
}
