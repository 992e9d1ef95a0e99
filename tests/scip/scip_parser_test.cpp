// ScipParser on captures built from the SCIP 2.0 / 1.1 specifications: the
// worked example of README.md byte for byte, full scans in every encoding,
// and every error path. Expected values come from the specification (hand
// computed) or from tests/scip/scip_capture.hpp, never from the parser.
#include "machines/scip/scip_parser.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/ring.hpp"
#include "tests/scip/scip_capture.hpp"
#include "tests/scip/scip_recorder.hpp"

using namespace ugv::scip;
using namespace scip_test;

namespace {

struct Rig {
  ScipParser p;
  Recorder r;
  Rig() { p.connect(r.listener()); }
  void in(const std::string& s) { feed(p, s); }
  bool took(ParserEdge e) const { return p.last_edge() == static_cast<uint8_t>(e); }
};

std::vector<uint32_t> ranges_of(const Scan& s) { return std::vector<uint32_t>(s.range_mm, s.range_mm + s.count); }

const std::string kMdEcho = "MD0044072501000";
const std::string kMdAck = simple_reply(kMdEcho, "00");  // MD0044072501000 \n 00P \n \n

}  // namespace

TEST(ScipParser, ReadmeWorkedExampleByteForByte) {
  // GD for steps 384..385, cluster 1: 1000 mm ahead, then error code 5.
  // Status "00" → sum 'P'; timestamp 16 000 000 ms = "m2@0", sum 0x10F → '?';
  // data "0?X" (1000) "005" (5), sum 0x15C → 'L'.
  Rig t;
  t.in("GD0384038501\n00P\nm2@0?\n0?X005L\n\n");
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_TRUE(t.took(ParserEdge::scan));
  const Scan& s = t.r.scans[0];
  EXPECT_EQ(s.echo.command, Command::GD);
  EXPECT_EQ(s.protocol, Protocol::Scip20);
  EXPECT_STREQ(s.status.code, "00");
  EXPECT_TRUE(s.has_timestamp);
  EXPECT_EQ(s.timestamp_ms, 16000000u);
  EXPECT_EQ(s.echo.first_step, 384);
  EXPECT_EQ(s.echo.last_step, 385);
  EXPECT_EQ(s.echo.cluster, 1);
  ASSERT_EQ(s.count, 2);
  EXPECT_EQ(s.range_mm[0], 1000);
  EXPECT_EQ(s.range_mm[1], 5);  // kept as received
  EXPECT_TRUE(s.valid(0));
  EXPECT_FALSE(s.valid(1));    // an error code, not a distance
  EXPECT_FALSE(s.valid(2));    // beyond the scan
  EXPECT_EQ(s.invalid_count(), 1);
  EXPECT_EQ(s.step(1), 385);
  EXPECT_EQ(s.reply_offset, 0u);
  EXPECT_EQ(t.p.counters().scans, 1u);
  EXPECT_EQ(t.p.counters().errors(), 0u);
  EXPECT_EQ(t.p.bytes(), 32u);
  EXPECT_TRUE(t.p.state() == ParserState::Idle);
  EXPECT_FALSE(t.p.unfinished());
}

TEST(ScipParser, FullMdScanWithAcknowledgement) {
  // 682 steps · 3 characters = 2046 = 31 blocks of 64 and a short block of 62.
  const auto ranges = pattern(682);
  Rig t;
  t.in(kMdAck);
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::MD);
  EXPECT_STREQ(t.r.replies[0].status.code, "00");
  EXPECT_EQ(t.r.replies[0].echo.first_step, 44);
  EXPECT_EQ(t.r.replies[0].echo.last_step, 725);
  EXPECT_TRUE(t.took(ParserEdge::reply_end));
  const std::string data = scan_reply(kMdEcho, 123456, ranges);
  EXPECT_EQ(std::count(data.begin(), data.end(), '\n'), 2 + 1 + 32 + 1);
  t.in(data);
  ASSERT_EQ(t.r.scans.size(), 1u);
  const Scan& s = t.r.scans[0];
  EXPECT_EQ(s.echo.command, Command::MD);
  EXPECT_STREQ(s.status.code, "99");
  EXPECT_EQ(s.timestamp_ms, 123456u);
  EXPECT_EQ(s.echo.scans, 0);  // continuous
  EXPECT_EQ(ranges_of(s), ranges);
  EXPECT_EQ(s.reply_offset, kMdAck.size());
  size_t invalid = 0;
  for (size_t i = 0; i < ranges.size(); ++i) {
    EXPECT_EQ(s.valid(static_cast<uint16_t>(i)), ranges[i] >= 20) << i;
    invalid += ranges[i] < 20 ? 1 : 0;
  }
  EXPECT_EQ(s.invalid_count(), invalid);
  EXPECT_GT(invalid, 10u);
  EXPECT_EQ(t.p.counters().errors(), 0u);
}

TEST(ScipParser, TwoCharacterEncodingsMsAndGs) {
  Rig t;
  const auto a = pattern(341, 4095, 2);  // MS 44..725 in clusters of 2
  t.in(scan_reply(md_echo("MS", 44, 725, 2, 0, 0), 77, a));
  const auto b = pattern(257, 4095, 3);  // GS 0..768 in clusters of 3
  t.in(scan_reply(gd_echo("GS", 0, 768, 3), 78, b));
  ASSERT_EQ(t.r.scans.size(), 2u);
  EXPECT_EQ(t.r.scans[0].echo.command, Command::MS);
  EXPECT_EQ(ranges_of(t.r.scans[0]), a);
  EXPECT_EQ(t.r.scans[0].step(1), 46);
  EXPECT_EQ(t.r.scans[1].echo.command, Command::GS);
  EXPECT_EQ(ranges_of(t.r.scans[1]), b);
  EXPECT_EQ(t.r.scans[1].step(256), 768);
  EXPECT_EQ(t.p.counters().errors(), 0u);
}

TEST(ScipParser, ClusteredScanAndValueAcrossBlocks) {
  // 228 values of 3 characters = 684 = 10 blocks of 64 and one of 44; values
  // 21, 42, … start inside one block and end in the next.
  Rig t;
  const auto r = pattern(expected_count(44, 725, 3), 5600, 4);
  ASSERT_EQ(r.size(), 228u);
  t.in(scan_reply(md_echo("MD", 44, 725, 3, 0, 0), 1, r));
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(ranges_of(t.r.scans[0]), r);
  EXPECT_EQ(t.r.scans[0].step(227), 44 + 227 * 3);
}

TEST(ScipParser, DataThatFillsTheLastBlockExactly) {
  // 64 values · 3 = 192 = three full blocks, no short one.
  Rig t;
  const auto r = pattern(64, 5600, 5);
  t.in(scan_reply(gd_echo("GD", 0, 63, 1), 9, r));
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(ranges_of(t.r.scans[0]), r);
}

TEST(ScipParser, FiniteMdCountsDownInTheEcho) {
  Rig t;
  t.in(simple_reply(md_echo("MD", 44, 725, 1, 0, 2), "00"));
  t.in(scan_reply(md_echo("MD", 44, 725, 1, 0, 1), 10, pattern(682)));
  t.in(scan_reply(md_echo("MD", 44, 725, 1, 0, 0), 110, pattern(682)));
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.scans, 2);
  ASSERT_EQ(t.r.scans.size(), 2u);
  EXPECT_EQ(t.r.scans[0].echo.scans, 1);
  EXPECT_EQ(t.r.scans[1].echo.scans, 0);
  EXPECT_EQ(t.r.scans[1].timestamp_ms, 110u);
}

TEST(ScipParser, EchoWithStringCharacters) {
  Rig t;
  t.in(simple_reply("BM;laser_1", "00"));
  t.in(scan_reply(kMdEcho + ";scan@2", 5, pattern(682)));
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::BM);
  EXPECT_EQ(t.r.scans.size(), 1u);
  // More than 16 string characters is no echo.
  t.in(simple_reply("BM;12345678901234567", "00"));
  EXPECT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.p.counters().framing_errors, 1u);
}

TEST(ScipParser, BadSumInABlockDropsTheScan) {
  Rig t;
  std::string bad = scan_reply(kMdEcho, 5, pattern(682));
  // The 5th block's sum character: echo(16) + status(4) + timestamp(6) + 4 blocks of 66.
  const size_t at = 16 + 4 + 6 + 4 * 66 + 64;
  ASSERT_EQ(bad[at + 1], '\n');
  bad[at] = bad[at] == '0' ? '1' : '0';
  t.in(bad);
  EXPECT_TRUE(t.r.scans.empty());
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Sum);
  EXPECT_EQ(t.r.errors[0].command, Command::MD);
  EXPECT_EQ(t.r.errors[0].offset, at - 64);  // the first byte of that block
  EXPECT_EQ(t.p.counters().sum_errors, 1u);
  // The rest of the broken reply is dropped up to its empty line; the next reply is read.
  EXPECT_TRUE(t.took(ParserEdge::resync_end));
  t.in(scan_reply(kMdEcho, 6, pattern(682)));
  EXPECT_EQ(t.r.scans.size(), 1u);
}

TEST(ScipParser, BadCharacterWithMatchingSum) {
  // "0?X" with '0' replaced by 'p' (0x70 = 0x30 + 64): a sum covers 6 bits only,
  // so the block's sum holds and the character itself must be checked.
  Rig u;
  const std::string reply = "GD0384038401\n00P\nm2@0?\n" + summed("p?X") + "\n";
  u.in(reply);
  EXPECT_TRUE(u.r.scans.empty());
  ASSERT_EQ(u.r.errors.size(), 1u);
  EXPECT_EQ(u.r.errors[0].kind, ErrorKind::Framing);
  EXPECT_EQ(u.r.errors[0].framing, Framing::Character);
  EXPECT_EQ(u.r.errors[0].offset, 23u);
  EXPECT_TRUE(u.took(ParserEdge::resync_end));
}

TEST(ScipParser, ValueBeyondSixteenBits) {
  Rig t;
  t.in("GD0384038401\n00P\nm2@0?\n" + summed("ooo") + "\n");  // 262143
  EXPECT_TRUE(t.r.scans.empty());
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Value);
}

TEST(ScipParser, MoreValuesThanTheEchoAsksFor) {
  Rig t;
  t.in("GD0384038401\n00P\nm2@0?\n" + summed(encode(1000, 3) + encode(2000, 3)) + "\n");
  EXPECT_TRUE(t.r.scans.empty());
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Count);
}

TEST(ScipParser, ABlockAfterAShortBlock) {
  Rig t;
  // Two values sent as two short blocks: only the last block may be short.
  t.in("GD0384038501\n00P\nm2@0?\n" + summed(encode(1000, 3)) + summed(encode(2000, 3)) + "\n");
  EXPECT_TRUE(t.r.scans.empty());
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Block);
}

TEST(ScipParser, ALineWithOnlyASumCharacter) {
  Rig t;
  t.in("GD0384038401\n00P\nm2@0?\n0\n\n");
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Block);
  EXPECT_TRUE(t.r.scans.empty());
}

TEST(ScipParser, ReplyEndsBeforeAllValues) {
  Rig t;
  std::string r = scan_reply(kMdEcho, 5, pattern(682));
  // Keep echo, status, timestamp and 10 blocks, then the empty line.
  r = r.substr(0, 16 + 4 + 6 + 10 * 66) + "\n";
  t.in(r);
  EXPECT_TRUE(t.r.scans.empty());
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Truncated);
  EXPECT_EQ(t.r.errors[0].offset, r.size() - 1);
  EXPECT_TRUE(t.took(ParserEdge::truncated));
  EXPECT_TRUE(t.p.state() == ParserState::Idle);
  // A reply with no data line at all.
  t.in("GD0384038401\n00P\nm2@0?\n\n");
  EXPECT_EQ(t.p.counters().framing_errors, 2u);
  // A 2-character value cut in half: 3 characters of data.
  t.in("GS0384038502\n00P\nm2@0?\n" + summed("CBC") + "\n");
  EXPECT_EQ(t.p.counters().framing_errors, 3u);
  EXPECT_TRUE(t.r.scans.empty());
}

TEST(ScipParser, ReplyCutOffByTheNextEcho) {
  // The sensor was reset mid-reply: a new MD data reply starts where the next
  // block of the old one should be.
  ASSERT_NE(sum_of(kMdEcho.substr(0, 14)), kMdEcho[14]);  // the echo is no valid block
  Rig t;
  const std::string full = scan_reply(kMdEcho, 5, pattern(682));
  const std::string cut = full.substr(0, 16 + 4 + 6 + 10 * 66);
  t.in(cut);
  t.in(scan_reply(kMdEcho, 105, pattern(682, 5600, 9)));
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::CutOff);
  EXPECT_EQ(t.r.errors[0].offset, cut.size());
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(t.r.scans[0].timestamp_ms, 105u);
  EXPECT_EQ(ranges_of(t.r.scans[0]), pattern(682, 5600, 9));
  EXPECT_EQ(t.r.scans[0].reply_offset, cut.size());
}

TEST(ScipParser, GarbageBetweenReplies) {
  Rig t;
  t.in(std::string("line noise\n\x00\xff\x13\n", 15));
  t.in(simple_reply("BM", "00"));
  // Noise glued to the front of an echo: the echo is found at the line's end.
  t.in("#~!" + kMdAck);
  t.in("\n\n");  // stray LFs between replies carry nothing
  t.in(simple_reply("QT", "00"));
  ASSERT_EQ(t.r.replies.size(), 3u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::BM);
  EXPECT_EQ(t.r.replies[1].echo.command, Command::MD);
  EXPECT_EQ(t.r.replies[1].reply_offset, 15u + 8u + 3u);
  EXPECT_EQ(t.r.replies[2].echo.command, Command::QT);
  ASSERT_EQ(t.r.errors.size(), 2u);  // one per burst of noise
  EXPECT_EQ(t.r.errors[0].framing, Framing::Garbage);
  EXPECT_EQ(t.r.errors[0].offset, 0u);
  EXPECT_EQ(t.r.errors[0].command, Command::None);
  EXPECT_EQ(t.r.errors[1].framing, Framing::Garbage);
  EXPECT_EQ(t.r.errors[1].offset, 23u);
}

TEST(ScipParser, OverlongLinesInEveryPartOfAReply) {
  const std::string l130(130, 'A');
  struct Case {
    std::string input;
    ParserEdge edge;
  };
  const std::vector<Case> cases = {
      {l130 + "\n", ParserEdge::garbage},
      {"BM\n" + l130 + "\n", ParserEdge::status_bad},
      {"BM\n00P\n" + l130 + "\n", ParserEdge::trailer_bad},
      {"GD0384038501\n00P\n" + l130 + "\n", ParserEdge::timestamp_bad},
      {"VV\n00P\n" + l130 + "\n", ParserEdge::info_bad},
      // A lost LF between two blocks makes one line of 130.
      {"GD0000076801\n00P\nm2@0?\n" + std::string(66, '0') + "\n", ParserEdge::data_bad},
  };
  for (const Case& c : cases) {
    Rig t;
    t.in(c.input);
    EXPECT_TRUE(t.took(c.edge)) << c.input.substr(0, 20);
    ASSERT_EQ(t.r.errors.size(), 1u) << c.input.substr(0, 20);
    EXPECT_EQ(t.r.errors[0].framing, Framing::Overlong);
    // After the LF, the next reply is read normally.
    t.in("\n" + simple_reply("RS", "00"));
    ASSERT_EQ(t.r.replies.size(), 1u);
    EXPECT_EQ(t.r.replies[0].echo.command, Command::RS);
  }
  // Between replies an overlong line belongs to no reply.
  Rig u;
  u.in(simple_reply("BM", "00") + l130 + "\n");
  ASSERT_EQ(u.r.errors.size(), 1u);
  EXPECT_EQ(u.r.errors[0].command, Command::None);
  EXPECT_EQ(u.r.errors[0].offset, 8u);
  EXPECT_EQ(u.p.bytes(), 8u + 131u);
  // An overlong line while resynchronising is dropped without a second report.
  Rig t;
  t.in("junk\n" + l130 + l130 + "\n\n" + simple_reply("BM", "00"));
  EXPECT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.replies.size(), 1u);
}

TEST(ScipParser, StatusLineErrors) {
  Rig t;
  t.in("BM\n00Q\n\n");  // wrong sum
  EXPECT_TRUE(t.took(ParserEdge::resync_end));
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Sum);
  EXPECT_EQ(t.r.errors[0].offset, 3u);
  t.in("BM\n00\n\n");  // no sum: a length no status has
  ASSERT_EQ(t.r.errors.size(), 2u);
  EXPECT_EQ(t.r.errors[1].framing, Framing::Status);
  t.in("BM\n\n");  // no status at all
  ASSERT_EQ(t.r.errors.size(), 3u);
  EXPECT_EQ(t.r.errors[2].framing, Framing::Status);
  t.in("G00076801\n00P\n\n");  // a SCIP 1.1 echo with a SCIP 2.0 status
  ASSERT_EQ(t.r.errors.size(), 4u);
  EXPECT_EQ(t.r.errors[3].framing, Framing::Status);
  EXPECT_TRUE(t.r.replies.empty());
  t.in(simple_reply("BM", "00"));
  EXPECT_EQ(t.r.replies.size(), 1u);
}

TEST(ScipParser, StatusErrorsAreReportedNotDecoded) {
  Rig t;
  t.in(simple_reply(kMdEcho, "04"));                  // end step out of range
  t.in(simple_reply(gd_echo("GD", 44, 725, 1), "10"));  // laser off
  t.in(simple_reply("BM", "01"));                     // laser malfunction
  t.in(simple_reply("BM", "02"));                     // already on: success
  t.in(simple_reply("QT", "0E"));
  t.in(simple_reply(md_echo("MD", 44, 725, 1, 0, 0), "50"));  // hardware trouble instead of data
  ASSERT_EQ(t.r.errors.size(), 5u);
  const char* codes[] = {"04", "10", "01", "0E", "50"};
  const Command cmds[] = {Command::MD, Command::GD, Command::BM, Command::QT, Command::MD};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(t.r.errors[i].kind, ErrorKind::Status) << i;
    EXPECT_STREQ(t.r.errors[i].status.code, codes[i]) << i;
    EXPECT_EQ(t.r.errors[i].command, cmds[i]) << i;
  }
  EXPECT_EQ(t.r.errors[0].offset, 16u);  // its status line
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_STREQ(t.r.replies[0].status.code, "02");
  EXPECT_TRUE(t.r.scans.empty());
  EXPECT_EQ(t.p.counters().status_errors, 5u);
}

TEST(ScipParser, TimestampLineErrors) {
  Rig t;
  t.in("GD0384038501\n00P\nm2@0!\n0?X005L\n\n");  // wrong sum
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Sum);
  EXPECT_EQ(t.r.errors[0].offset, 17u);
  t.in("GD0384038501\n00P\nm2@\n0?X005L\n\n");  // too short
  ASSERT_EQ(t.r.errors.size(), 2u);
  EXPECT_EQ(t.r.errors[1].framing, Framing::Timestamp);
  std::string bad_char = "m2@";
  bad_char += '\x7f';
  t.in("GD0384038501\n00P\n" + summed(bad_char) + "0?X005L\n\n");
  ASSERT_EQ(t.r.errors.size(), 3u);
  EXPECT_EQ(t.r.errors[2].framing, Framing::Timestamp);
  t.in("GD0384038501\n00P\n\n");  // reply ends after its status
  ASSERT_EQ(t.r.errors.size(), 4u);
  EXPECT_EQ(t.r.errors[3].framing, Framing::Truncated);
  EXPECT_TRUE(t.r.scans.empty());
}

TEST(ScipParser, EchoOfAStepRangeWithoutData) {
  Rig t;
  // End before start: the sensor answers "05" with no data; data after "00" is a framing error.
  t.in("GD0385038401\n00P\nm2@0?\n0?XL\n\n");
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Echo);
  t.in(simple_reply(gd_echo("GD", 385, 384, 1), "05"));
  ASSERT_EQ(t.r.errors.size(), 2u);
  EXPECT_EQ(t.r.errors[1].kind, ErrorKind::Status);
}

TEST(ScipParser, ANewEchoWhereTheNextLineShouldBe) {
  struct Case {
    std::string broken;
    ParserEdge edge;
  };
  const std::vector<Case> cases = {
      {"MD0044072501000\n", ParserEdge::status_cut},           // status line lost
      {"GD0384038501\n00P\n", ParserEdge::timestamp_cut},      // timestamp lost
      {"BM\n00P\n", ParserEdge::trailer_cut},                  // empty line lost
      {"PP\n00P\nDMIN:20;4\n", ParserEdge::info_cut},                 // empty line lost
  };
  for (const Case& c : cases) {
    Rig t;
    t.in(c.broken);
    t.in("QT\n");
    EXPECT_TRUE(t.took(c.edge)) << c.broken;
    t.in("00P\n\n");
    ASSERT_EQ(t.r.errors.size(), 1u) << c.broken;
    EXPECT_EQ(t.r.errors[0].framing, Framing::CutOff);
    EXPECT_EQ(t.r.errors[0].offset, c.broken.size());
    ASSERT_EQ(t.r.replies.size(), 1u);
    EXPECT_EQ(t.r.replies[0].echo.command, Command::QT);
    EXPECT_EQ(t.r.replies[0].reply_offset, c.broken.size());
  }
}

TEST(ScipParser, TrailerAndInfoLineErrors) {
  Rig t;
  t.in("BM\n00P\nxyz\n\n");
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::Trailer);
  EXPECT_TRUE(t.r.replies.empty());  // a reply is only passed on when complete
  t.in("PP\n00P\nDMIN:20;5\n\n");  // wrong sum
  ASSERT_EQ(t.r.errors.size(), 2u);
  EXPECT_EQ(t.r.errors[1].kind, ErrorKind::Sum);
  EXPECT_EQ(t.r.errors[1].offset, 19u);
  t.in("PP\n00P\nDMIN:20\n\n");  // no ';' and sum
  ASSERT_EQ(t.r.errors.size(), 3u);
  EXPECT_EQ(t.r.errors[2].framing, Framing::Info);
  EXPECT_TRUE(t.r.replies.empty());
}

TEST(ScipParser, ParameterReplyOfTheSpecification) {
  // The PP example of the specification (its "ARES" sum, printed '/', is '\').
  Rig t;
  t.in("PP\n00P\nDMIN:20;4\nDMAX:5600;_\nARES:1024;\\\nAMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n");
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::PP);
  EXPECT_EQ(t.r.replies[0].info_lines, 7);
  ASSERT_EQ(t.r.info.size(), 7u);
  EXPECT_EQ(t.r.info[0], "DMIN:20");
  EXPECT_EQ(t.r.info[5], "AFRT:384");
  EXPECT_EQ(t.r.errors.size(), 0u);
  EXPECT_TRUE(t.took(ParserEdge::info_end));
  t.in("VV\n00P\nPROD:URG-04LX;" + std::string(1, sum_of("PROD:URG-04LX")) + "\n\n");
  t.in("II\n00P\nSTAT:ok;" + std::string(1, sum_of("STAT:ok")) + "\n\n");
  ASSERT_EQ(t.r.replies.size(), 3u);
  EXPECT_EQ(t.r.replies[1].echo.command, Command::VV);
  EXPECT_EQ(t.r.replies[1].info_lines, 1);
  EXPECT_EQ(t.r.info[7], "PROD:URG-04LX");
  EXPECT_EQ(t.r.replies[2].echo.command, Command::II);
  t.in(simple_reply("VV", "0E"));  // a refused VV has no lines
  EXPECT_EQ(t.p.counters().status_errors, 1u);
}

TEST(ScipParser, Scip11GReply) {
  // SCIP 1.1: "G" start(3) end(3) cluster(2), status "0" without sum, 64-character
  // data lines without sums. 769 values · 2 = 1538 = 24 lines of 64 and one of 2.
  Rig t;
  const auto r = pattern(769, 4095, 6);
  const std::string reply = g11_reply(0, 768, 1, r);
  t.in(reply);
  ASSERT_EQ(t.r.scans.size(), 1u);
  const Scan& s = t.r.scans[0];
  EXPECT_EQ(s.echo.command, Command::G);
  EXPECT_EQ(s.protocol, Protocol::Scip11);
  EXPECT_STREQ(s.status.code, "0");
  EXPECT_FALSE(s.has_timestamp);
  EXPECT_EQ(s.echo.first_step, 0);
  EXPECT_EQ(s.echo.last_step, 768);
  EXPECT_EQ(ranges_of(s), r);
  EXPECT_EQ(t.p.counters().errors(), 0u);
  // The old firmware's own example command "G00076801".
  EXPECT_EQ(reply.substr(0, 10), "G00076801\n");
}

TEST(ScipParser, Scip11MsReply) {
  Rig t;
  const auto r = pattern(341, 4095, 7);
  t.in(ms11_reply(md_echo("MS", 44, 725, 2, 0, 0), r));
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(t.r.scans[0].echo.command, Command::MS);
  EXPECT_EQ(t.r.scans[0].protocol, Protocol::Scip11);
  EXPECT_EQ(ranges_of(t.r.scans[0]), r);
}

TEST(ScipParser, Scip11ErrorsAndSwitchReply) {
  Rig t;
  t.in("SCIP2.0\n0\n\n");  // switched to SCIP 2.0 (the specification's reply)
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::Scip20);
  EXPECT_EQ(t.r.replies[0].protocol, Protocol::Scip11);
  t.in("G00076801\n1\n\n");  // refused
  t.in("QT\nE\n\n");         // a command SCIP 1.1 does not know
  ASSERT_EQ(t.r.errors.size(), 2u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Status);
  EXPECT_EQ(t.r.errors[0].protocol, Protocol::Scip11);
  EXPECT_STREQ(t.r.errors[0].status.code, "1");
  EXPECT_EQ(t.r.errors[1].command, Command::QT);
  // An odd-length data line cannot hold 2-character values.
  t.in("G38438501\n0\n" + encode(1000, 2) + "0\n\n");
  ASSERT_EQ(t.r.errors.size(), 3u);
  EXPECT_EQ(t.r.errors[2].framing, Framing::Block);
  EXPECT_TRUE(t.r.scans.empty());
}

TEST(ScipParser, Scip11ReplyCutOffByAnEcho) {
  // Without sums, the odd length of the 1.1 echoes tells them from data.
  Rig t;
  const auto r = pattern(769, 4095, 8);
  const std::string full = g11_reply(0, 768, 1, r);
  const std::string cut = full.substr(0, 12 + 5 * 65);
  t.in(cut);
  t.in(full);
  EXPECT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].framing, Framing::CutOff);
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(ranges_of(t.r.scans[0]), r);
  EXPECT_TRUE(t.took(ParserEdge::scan));
}

TEST(ScipParser, UnfinishedInputAtTheEnd) {
  Rig t;
  EXPECT_FALSE(t.p.unfinished());
  t.in("BM\n00P\n\nQT");
  EXPECT_TRUE(t.p.unfinished());  // a line between replies, not yet ended
  EXPECT_EQ(t.p.unfinished_offset(), 8u);
  t.in("\n00P");
  EXPECT_TRUE(t.p.unfinished());
  EXPECT_EQ(t.p.unfinished_offset(), 8u);  // where the unfinished reply began
  t.in("\n\n");
  EXPECT_FALSE(t.p.unfinished());
  t.in("junk\nmore");
  EXPECT_FALSE(t.p.unfinished());  // garbage is reported already
}

// The same results whether the bytes arrive in one chunk, one per call, or in
// bursts drained from a ring with a per-release budget.
TEST(ScipParser, ByteByByteEquivalence) {
  std::string capture;
  capture += kMdAck;
  for (uint32_t k = 0; k < 3; ++k) capture += scan_reply(kMdEcho, 100 * k, pattern(682, 5600, k));
  capture += "noise\n";
  std::string bad = scan_reply(kMdEcho, 400, pattern(682));
  bad[16 + 4 + 6 + 64] ^= 1;  // first block's sum
  capture += bad;
  capture += simple_reply("BM", "01");
  capture += g11_reply(0, 768, 1, pattern(769, 4095));
  capture += "PP\n00P\nDMIN:20;4\n\n";
  capture += scan_reply(gd_echo("GS", 0, 768, 3), 5, pattern(257, 4095));
  capture += scan_reply(kMdEcho, 500, pattern(682)).substr(0, 300);  // cut off
  capture += std::string(200, 'x') + "\n";
  capture += "MD0044072501000\n99b\n";

  Rig whole;
  whole.in(capture);
  Rig single;
  for (char c : capture) single.p.feed(static_cast<uint8_t>(c));
  Rig ringed;
  ugv::rt::Ring<uint8_t, 64> ring;
  ringed.p.set_inbox(&ring, 7);
  size_t at = 0;
  uint32_t tick = 0;
  while (at < capture.size() || !ring.empty()) {
    while (at < capture.size() && ring.push(static_cast<uint8_t>(capture[at]))) ++at;
    ringed.p.release(ugv::rt::Release{tick++, 1, 0});
  }
  EXPECT_GT(whole.r.log.size(), 10u);
  EXPECT_EQ(whole.r.scans.size(), 5u);
  EXPECT_EQ(whole.r.log, single.r.log);
  EXPECT_EQ(whole.r.log_with_ticks, single.r.log_with_ticks);
  EXPECT_EQ(whole.r.log, ringed.r.log);
  EXPECT_EQ(whole.p.bytes(), capture.size());
  EXPECT_EQ(ringed.p.bytes(), capture.size());
  EXPECT_EQ(ringed.p.items_evaluated(), capture.size());
  EXPECT_EQ(whole.p.state_index(), ringed.p.state_index());
  EXPECT_EQ(whole.p.counters().errors(), ringed.p.counters().errors());
}

TEST(ScipParser, ReplyTickIsTheTickOfItsFirstByte) {
  Rig t;
  ugv::rt::Ring<uint8_t, 16> ring;
  t.p.set_inbox(&ring, 8);
  const std::string reply = "GD0384038501\n00P\nm2@0?\n0?X005L\n\n";
  size_t at = 0;
  // Ticks 100, 101: "BM\n00P\n\n" and "GD03"; the GD reply's first byte is taken at tick 101.
  const std::string all = simple_reply("BM", "00") + reply;
  uint32_t tick = 100;
  while (at < all.size() || !ring.empty()) {
    while (at < all.size() && ring.push(static_cast<uint8_t>(all[at]))) ++at;
    t.p.release(ugv::rt::Release{tick++, 1, 0});
  }
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].reply_tick, 100u);
  ASSERT_EQ(t.r.scans.size(), 1u);
  EXPECT_EQ(t.r.scans[0].reply_tick, 101u);
  EXPECT_EQ(t.r.scans[0].reply_offset, 8u);
  EXPECT_GE(t.p.budget_exhausted(), 3u);
}

TEST(ScipParser, BitRateReplies) {
  Rig t;
  t.in(simple_reply("SS750000", "00") + simple_reply("SS115200", "03") + simple_reply("SS038400", "04") +
       simple_reply("SS750000;tag", "00"));
  ASSERT_EQ(t.r.replies.size(), 3u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::SS);
  EXPECT_TRUE(t.r.replies[0].status.is("00"));
  EXPECT_TRUE(t.r.replies[1].status.is("03"));  // already at that rate: a success
  ASSERT_EQ(t.r.errors.size(), 1u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Status);
  EXPECT_EQ(t.r.errors[0].command, Command::SS);
  EXPECT_TRUE(t.r.errors[0].status.is("04"));
  EXPECT_EQ(t.r.replies[2].echo.command, Command::SS);
  // Not an SS echo: a rate of five digits, or letters in it.
  Rig u;
  u.in(simple_reply("SS75000", "00") + simple_reply("SS7500x0", "00"));
  EXPECT_TRUE(u.r.replies.empty());
  EXPECT_EQ(u.p.counters().framing_errors, 2u);
}

TEST(ScipParser, RestartLineDropsTheUnfinishedLine) {
  Rig t;
  t.in("\x13\x77garbled at the old rate");
  const uint64_t before = t.p.bytes();
  t.p.restart_line();
  EXPECT_EQ(t.p.bytes(), before);  // dropped, but still counted as input
  EXPECT_FALSE(t.p.unfinished());
  t.in(simple_reply("QT", "00"));
  ASSERT_EQ(t.r.replies.size(), 1u);
  EXPECT_EQ(t.r.replies[0].echo.command, Command::QT);
  EXPECT_EQ(t.r.replies[0].reply_offset, before);
  EXPECT_EQ(t.p.counters().errors(), 0u);
  // An overlong line being dropped to its LF ends there too.
  t.in(std::string(200, 'x'));
  const uint32_t framing = t.p.counters().framing_errors;
  t.p.restart_line();
  t.in(simple_reply("BM", "00"));
  EXPECT_EQ(t.r.replies.size(), 2u);
  EXPECT_EQ(t.p.counters().framing_errors, framing);
}

TEST(ScipParser, DecodesIntoALentRangeArray) {
  uint16_t lent[kMaxReturns] = {};
  ScipParserCore p(lent);
  Recorder r;
  p.connect(r.listener());
  const std::vector<uint32_t> ranges = pattern(682);
  feed(p, scan_reply(kMdEcho, 7, ranges));
  ASSERT_EQ(r.scans.size(), 1u);
  for (size_t i = 0; i < ranges.size(); ++i) ASSERT_EQ(lent[i], ranges[i]) << i;
  EXPECT_EQ(ranges_of(r.scans[0]), ranges);
}

namespace {

// Block j of a 682-step MD data reply: after the echo (16), status (4) and
// timestamp (6) lines, 66 bytes a block (64 characters, the sum, LF).
size_t block_at(size_t j) { return 16 + 4 + 6 + 66 * j; }
// Puts character `c` at `i` of block j and makes the block's sum right again.
void set_char(std::string& reply, size_t j, size_t i, char c) {
  reply[block_at(j) + i] = c;
  uint32_t sum = 0;
  for (size_t k = 0; k < 64; ++k) sum += static_cast<uint8_t>(reply[block_at(j) + k]);
  reply[block_at(j) + 64] = static_cast<char>((sum & 0x3F) + 0x30);
}

// Feeds `capture` through a ring of N bytes, `chunk` bytes pushed per release,
// into `rig`'s parser either byte by byte (set_inbox: one evaluation a byte) or
// a line at a time (set_ring).
template <size_t N>
void through_ring(Rig& rig, const std::string& capture, size_t chunk, uint16_t budget, bool lines) {
  ugv::rt::Ring<uint8_t, N> ring;
  if (lines) {
    rig.p.set_ring(&ring, budget);
  } else {
    rig.p.set_inbox(&ring, budget);
  }
  size_t at = 0;
  uint32_t tick = 0;
  while (at < capture.size() || !ring.empty()) {
    for (size_t k = 0; k < chunk && at < capture.size() && ring.push(static_cast<uint8_t>(capture[at])); ++k) ++at;
    rig.p.release(ugv::rt::Release{tick++, 1, 0});
  }
  rig.p.set_ring<N>(nullptr, 0);
  rig.p.set_inbox(nullptr, 0);
}

// Every kind of line the fast path copies and then judges: good scans, a bad
// block sum, a character outside 0x30..0x6F inside a block, a block with a lost
// LF (two blocks in one line: overlong), garbage, an overlong line between
// replies, a reply cut off by the next echo, info lines, SCIP 1.1.
std::string mixed_capture() {
  std::string capture;
  capture += kMdAck;
  for (uint32_t k = 0; k < 3; ++k) capture += scan_reply(kMdEcho, 100 * k, pattern(682, 5600, k));
  capture += "noise\n";
  std::string bad_sum = scan_reply(kMdEcho, 400, pattern(682));
  bad_sum[16 + 4 + 6 + 64] ^= 1;  // first block's sum
  capture += bad_sum;
  std::string bad_char = scan_reply(kMdEcho, 410, pattern(682));
  set_char(bad_char, 1, 10, '~');  // inside the second block, its sum right
  capture += bad_char;
  std::string lost_lf = scan_reply(kMdEcho, 420, pattern(682));
  lost_lf.erase(block_at(3) + 65, 1);  // the fourth block runs into the fifth
  capture += lost_lf;
  capture += scan_reply(kMdEcho, 430, pattern(682, 5600, 7));
  capture += simple_reply("BM", "01");
  capture += g11_reply(0, 768, 1, pattern(769, 4095));
  capture += "PP\n00P\nDMIN:20;4\n\n";
  capture += scan_reply(gd_echo("GS", 0, 768, 3), 5, pattern(257, 4095));
  capture += scan_reply(kMdEcho, 500, pattern(682)).substr(0, 300);  // cut off
  capture += std::string(200, 'x') + "\n";
  capture += scan_reply(kMdEcho, 600, pattern(682, 5600, 3));
  capture += "MD0044072501000\n99b\n";
  return capture;
}

}  // namespace

// set_ring() takes the same bytes as set_inbox() with the same budget, and
// gives the same events at the same ticks, the same counters and state, while
// the bytes inside a line are no evaluation: the ring's storage wraps inside
// lines and the budget ends releases inside lines and at their LF.
TEST(ScipParser, LineAtATimeRingEqualsByteByByte) {
  const std::string capture = mixed_capture();
  struct Case {
    size_t chunk;
    uint16_t budget;
  };
  for (const Case c : {Case{75, 128}, Case{150, 256}, Case{7, 5}, Case{64, 64}, Case{33, 1}}) {
    SCOPED_TRACE("chunk " + std::to_string(c.chunk) + " budget " + std::to_string(c.budget));
    Rig bytes, lines;
    through_ring<64>(bytes, capture, c.chunk, c.budget, false);
    through_ring<64>(lines, capture, c.chunk, c.budget, true);
    EXPECT_GE(lines.r.scans.size(), 5u);
    EXPECT_EQ(bytes.r.scans.size(), lines.r.scans.size());
    EXPECT_EQ(bytes.r.log_with_ticks, lines.r.log_with_ticks);
    EXPECT_EQ(bytes.p.bytes(), capture.size());
    EXPECT_EQ(lines.p.bytes(), capture.size());
    EXPECT_EQ(lines.p.ring_bytes(), capture.size());
    EXPECT_EQ(bytes.p.state_index(), lines.p.state_index());
    EXPECT_EQ(bytes.p.counters().sum_errors, lines.p.counters().sum_errors);
    EXPECT_EQ(bytes.p.counters().framing_errors, lines.p.counters().framing_errors);
    EXPECT_EQ(bytes.p.counters().status_errors, lines.p.counters().status_errors);
    EXPECT_EQ(bytes.p.transitions_fired(), lines.p.transitions_fired());
    EXPECT_EQ(lines.p.transitions_refused(), 0u);  // never two transitions in one evaluation
    EXPECT_EQ(bytes.p.budget_exhausted(), lines.p.ring_budget_exhausted());
    // Far fewer evaluations than bytes: only the lines' first bytes, LFs and overflows.
    EXPECT_EQ(lines.p.items_evaluated(), 0u);
    EXPECT_EQ(bytes.p.items_evaluated(), capture.size());
  }
}

// A corrupted line taken a line at a time is reported and its scan dropped,
// never decoded into a value that is passed on.
TEST(ScipParser, LineAtATimeDropsCorruptedLines) {
  const auto ranges = pattern(682);
  std::string bad_sum = scan_reply(kMdEcho, 1, ranges);
  bad_sum[block_at(5) + 64] ^= 2;  // sixth block's sum
  std::string bad_char = scan_reply(kMdEcho, 2, ranges);
  set_char(bad_char, 2, 3, 0x7F);  // outside 0x30..0x6F, the block's sum right
  std::string lost_lf = scan_reply(kMdEcho, 3, ranges);
  lost_lf.erase(block_at(0) + 65, 1);
  Rig t;
  through_ring<512>(t, bad_sum + bad_char + lost_lf + scan_reply(kMdEcho, 4, ranges), 75, 128, true);
  ASSERT_EQ(t.r.scans.size(), 1u);  // only the intact one
  EXPECT_EQ(t.r.scans[0].timestamp_ms, 4u);
  EXPECT_EQ(ranges_of(t.r.scans[0]), ranges);
  EXPECT_EQ(t.p.counters().sum_errors, 1u);
  EXPECT_EQ(t.p.counters().framing_errors, 2u);  // the character, the overlong line
  ASSERT_EQ(t.r.errors.size(), 3u);
  EXPECT_EQ(t.r.errors[0].kind, ErrorKind::Sum);
  EXPECT_EQ(t.r.errors[1].framing, Framing::Character);
  EXPECT_EQ(t.r.errors[2].framing, Framing::Overlong);
}

// The owner of a lent range array hears of its reuse before the next scan's
// first value is written (at the status line), so it can take back what it
// lent; a scan that fails counts as begun too.
TEST(ScipParser, ReuseHookComesBeforeTheArrayIsWritten) {
  static uint16_t lent[kMaxReturns] = {};
  ScipParserCore p(lent);
  Recorder r;
  p.connect(r.listener());
  struct Owner {
    const uint16_t* array;
    std::vector<uint16_t> seen;  // the array's first value at each call
    int calls = 0;
    static void reuse(void* self) {
      auto* o = static_cast<Owner*>(self);
      ++o->calls;
      o->seen.push_back(o->array[0]);
    }
  } owner{lent, {}, 0};
  p.set_reuse_hook(&Owner::reuse, &owner);
  const auto first = pattern(682, 5600, 1), second = pattern(682, 5600, 2);
  ASSERT_NE(first[0], second[0]);
  feed(p, kMdAck);
  EXPECT_EQ(owner.calls, 0);  // an acknowledgement carries no values
  std::string broken = scan_reply(kMdEcho, 1, first);
  broken[16 + 4 + 6 + 66 + 64] ^= 1;  // second block's sum: the first block is written
  feed(p, broken + scan_reply(kMdEcho, 2, first) + scan_reply(kMdEcho, 3, second).substr(0, 16 + 4));
  EXPECT_EQ(p.scans_begun(), 3u);
  ASSERT_EQ(owner.calls, 3);
  EXPECT_EQ(owner.seen[0], 0);          // nothing written yet
  EXPECT_EQ(owner.seen[2], first[0]);   // the complete scan still there at the next status line
  ASSERT_EQ(r.scans.size(), 1u);
  EXPECT_EQ(ranges_of(r.scans[0]), first);
}
