// The protocol constants and helpers, checked against values worked out by
// hand from the SCIP 2.0 specification (C-42-03320B) and docs/design.md §4.
#include "machines/scip/scip_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace ugv::scip;

namespace {
uint8_t sum_of(const char* s) { return sum_char(reinterpret_cast<const uint8_t*>(s), std::char_traits<char>::length(s)); }
uint32_t decoded(const char* s, uint8_t width) {
  uint32_t v = 0xDEADBEEF;
  EXPECT_TRUE(decode(reinterpret_cast<const uint8_t*>(s), width, v)) << s;
  return v;
}
std::string text(const uint8_t* p, size_t n) { return std::string(reinterpret_cast<const char*>(p), n); }
}  // namespace

TEST(ScipProtocol, SumCharactersOfTheSpecification) {
  // "00": 0x30+0x30 = 0x60, low 6 bits 0x20, +0x30 = 0x50 'P'.
  EXPECT_EQ(sum_of("00"), 'P');
  // "99": 0x39+0x39 = 0x72 → 0x32 → 0x62 'b'.
  EXPECT_EQ(sum_of("99"), 'b');
  // The PP example of the specification: "DMIN:20;4", "DMAX:5600;_",
  // "AMIN:44;7", "AMAX:725;o", "SCAN:600;e" (the sum covers the bytes before ';').
  EXPECT_EQ(sum_of("DMIN:20"), '4');
  EXPECT_EQ(sum_of("DMAX:5600"), '_');
  EXPECT_EQ(sum_of("AMIN:44"), '7');
  EXPECT_EQ(sum_of("AMAX:725"), 'o');
  EXPECT_EQ(sum_of("SCAN:600"), 'e');
  // The worked example of README.md: "0?X005" → 0x15C → 0x1C → 'L'.
  EXPECT_EQ(sum_of("0?X005"), 'L');
  EXPECT_EQ(sum_of(""), '0');
}

TEST(ScipProtocol, DecodesTheEncodingExamplesOfTheSpecification) {
  EXPECT_EQ(decoded("CB", 2), 1234u);       // 2-character example
  EXPECT_EQ(decoded("1Dh", 3), 5432u);      // 3-character example
  EXPECT_EQ(decoded("m2@0", 4), 16000000u);  // 4-character example (a timestamp)
  EXPECT_EQ(decoded("0?X", 3), 1000u);      // 15·64 + 40
  EXPECT_EQ(decoded("005", 3), 5u);
  EXPECT_EQ(decoded("oo", 2), 4095u);       // the largest 2-character value
  EXPECT_EQ(decoded("ooo", 3), 262143u);
}

TEST(ScipProtocol, DecodeRefusesCharactersOutsideTheAlphabet) {
  uint32_t v = 7;
  const uint8_t below[] = {'0', '/'};  // 0x2F
  const uint8_t above[] = {'p', '0'};  // 0x70
  EXPECT_FALSE(decode(below, 2, v));
  EXPECT_FALSE(decode(above, 2, v));
  EXPECT_EQ(v, 7u);  // untouched
}

TEST(ScipProtocol, EncodesWhatTheSpecificationDecodes) {
  uint8_t out[4];
  encode(1234, 2, out);
  EXPECT_EQ(text(out, 2), "CB");
  encode(5432, 3, out);
  EXPECT_EQ(text(out, 3), "1Dh");
  encode(16000000, 4, out);
  EXPECT_EQ(text(out, 4), "m2@0");
}

TEST(ScipProtocol, StepGeometryFollowsDesignSection4) {
  EXPECT_FLOAT_EQ(bearing_rad(kFrontStep), 0.0f);
  // Steps grow counter-clockwise: 256 steps (a quarter turn) below the front
  // step point right, i.e. +90° in the body frame; above it, left.
  EXPECT_NEAR(bearing_rad(128), static_cast<float>(M_PI / 2), 1e-6);
  EXPECT_NEAR(bearing_rad(640), static_cast<float>(-M_PI / 2), 1e-6);
  // The measurable span: (384−44)·360/1024 = 119.53° right, (725−384)·360/1024 = 119.88° left.
  EXPECT_NEAR(bearing_rad(kFirstMeasurableStep) * 180.0 / M_PI, 119.53125, 1e-4);
  EXPECT_NEAR(bearing_rad(kLastMeasurableStep) * 180.0 / M_PI, -119.8828125, 1e-4);
  EXPECT_NEAR(kStepAngle_rad * 180.0 / M_PI, 0.3515625, 1e-6);
  // 100 ms per revolution of 1024 steps: step 512 is measured 50 ms after step 0.
  EXPECT_EQ(step_offset_us(0), 0u);
  EXPECT_EQ(step_offset_us(512), 50000u);
  EXPECT_EQ(step_offset_us(384), 37500u);
  EXPECT_EQ(kLastMeasurableStep - kFirstMeasurableStep + 1, 682);
}

TEST(ScipProtocol, ReturnsPerReply) {
  EXPECT_EQ(returns_for(44, 725, 1), 682);
  EXPECT_EQ(returns_for(44, 725, 0), 682);  // 0 is taken as 1
  EXPECT_EQ(returns_for(44, 725, 3), 228);  // 682 steps: 227 clusters of 3 and one of 1
  EXPECT_EQ(returns_for(0, 768, 1), 769);
  EXPECT_EQ(returns_for(0, 768, 99), 8);
  EXPECT_EQ(returns_for(5, 5, 1), 1);
  EXPECT_EQ(returns_for(6, 5, 1), 0);    // end before start
  EXPECT_EQ(returns_for(0, 769, 1), 0);  // beyond the last step
}

TEST(ScipProtocol, FormatsCommandLines) {
  uint8_t out[kMaxCommandLine];
  ScanRequest md;  // defaults: MD 44..725, cluster 1, interval 0, continuous
  ASSERT_EQ(format_request(md, out, sizeof out), 16u);
  EXPECT_EQ(text(out, 16), "MD0044072501000\n");
  ScanRequest gs{Command::GS, 0, 768, 3, 0, 0};
  ASSERT_EQ(format_request(gs, out, sizeof out), 13u);
  EXPECT_EQ(text(out, 13), "GS0000076803\n");
  ScanRequest ms{Command::MS, 100, 200, 10, 9, 99};
  ASSERT_EQ(format_request(ms, out, sizeof out), 16u);
  EXPECT_EQ(text(out, 16), "MS0100020010999\n");

  EXPECT_EQ(format_request(ScanRequest{Command::MD, 10, 5, 1, 0, 0}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(ScanRequest{Command::MD, 0, 769, 1, 0, 0}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(ScanRequest{Command::MD, 0, 10, 100, 0, 0}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(ScanRequest{Command::MD, 0, 10, 1, 10, 0}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(ScanRequest{Command::MD, 0, 10, 1, 0, 100}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(ScanRequest{Command::BM, 0, 10, 1, 0, 0}, out, sizeof out), 0u);
  EXPECT_EQ(format_request(md, out, 15), 0u);  // does not fit

  ASSERT_EQ(format_command(Command::Scip20, out, sizeof out), 8u);
  EXPECT_EQ(text(out, 8), "SCIP2.0\n");
  ASSERT_EQ(format_command(Command::BM, out, sizeof out), 3u);
  EXPECT_EQ(text(out, 3), "BM\n");
  ASSERT_EQ(format_command(Command::RS, out, sizeof out), 3u);
  EXPECT_EQ(text(out, 3), "RS\n");
  EXPECT_EQ(format_command(Command::MD, out, sizeof out), 0u);
  EXPECT_EQ(format_command(Command::QT, out, 2), 0u);
  EXPECT_EQ(format_command(Command::SS, out, sizeof out), 0u);  // needs its rate
}

TEST(ScipProtocol, FormatsBitRateLines) {
  uint8_t out[kMaxCommandLine];
  ASSERT_EQ(format_bitrate(750000, out, sizeof out), 9u);
  EXPECT_EQ(text(out, 9), "SS750000\n");
  ASSERT_EQ(format_bitrate(19200, out, sizeof out), 9u);
  EXPECT_EQ(text(out, 9), "SS019200\n");
  EXPECT_EQ(format_bitrate(38400, out, sizeof out), 0u);  // not a URG-04LX rate
  EXPECT_EQ(format_bitrate(1000000, out, sizeof out), 0u);
  EXPECT_EQ(format_bitrate(115200, out, 8), 0u);
  for (uint32_t r : kBitrates) EXPECT_TRUE(is_bitrate(r)) << r;
  EXPECT_FALSE(is_bitrate(0));
  EXPECT_TRUE(is_bitrate(kPowerOnBitrate));
}

TEST(ScipProtocol, StatusMeanings) {
  const auto st = [](const char* s) {
    Status x;
    for (int i = 0; i < 2 && s[i] != '\0'; ++i) x.code[i] = s[i];
    return x;
  };
  EXPECT_TRUE(status_ok(Command::MD, Protocol::Scip20, st("00"), false));
  EXPECT_TRUE(status_ok(Command::MD, Protocol::Scip20, st("99"), true));
  EXPECT_FALSE(status_ok(Command::MD, Protocol::Scip20, st("00"), true));
  EXPECT_FALSE(status_ok(Command::MS, Protocol::Scip20, st("04"), false));
  EXPECT_TRUE(status_ok(Command::GD, Protocol::Scip20, st("00"), true));
  EXPECT_FALSE(status_ok(Command::GD, Protocol::Scip20, st("10"), true));  // laser off
  EXPECT_TRUE(status_ok(Command::BM, Protocol::Scip20, st("02"), false));  // already on
  EXPECT_FALSE(status_ok(Command::BM, Protocol::Scip20, st("01"), false));
  EXPECT_FALSE(status_ok(Command::QT, Protocol::Scip20, st("0E"), false));
  EXPECT_TRUE(status_ok(Command::Scip20, Protocol::Scip11, st("0"), false));
  EXPECT_FALSE(status_ok(Command::G, Protocol::Scip11, st("1"), true));
  EXPECT_TRUE(status_ok(Command::SS, Protocol::Scip20, st("00"), false));   // changed
  EXPECT_TRUE(status_ok(Command::SS, Protocol::Scip20, st("03"), false));   // already at that rate
  EXPECT_FALSE(status_ok(Command::SS, Protocol::Scip20, st("02"), false));  // not a rate
  EXPECT_FALSE(status_ok(Command::SS, Protocol::Scip20, st("04"), false));  // not for this model
  EXPECT_STREQ(command_name(Command::SS), "SS");
  EXPECT_EQ(range_width(Command::SS), 0);
  EXPECT_STREQ(command_name(Command::Scip20), "SCIP2.0");
  EXPECT_STREQ(command_name(Command::G), "G");
  EXPECT_EQ(range_width(Command::MD), 3);
  EXPECT_EQ(range_width(Command::GS), 2);
  EXPECT_EQ(range_width(Command::G), 2);
  EXPECT_EQ(range_width(Command::BM), 0);
}
