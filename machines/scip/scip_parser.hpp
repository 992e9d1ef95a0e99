#pragma once
// ScipParser: event-fed, one byte per evaluation. Decodes the replies of a
// Hokuyo URG-04LX line by line: the echo of the command, the status line, for
// scans the timestamp and the data blocks, the empty line that ends a reply.
// Bytes are only stored until their line ends; each line is judged (and a data
// block decoded) at its LF, so the per-byte path is a store and a compare.
// Fed from a ring with set_ring(), the bytes inside a line are not even an
// evaluation each: only a line's first byte, its LF and an overflow are (the
// events that can change the state), the rest is copied in a tight loop.
//
//           echo line                    MD/MS "99", GD/GS "00"
//  ┌──────┐ echo ┌────────┐ status_timestamp ┌───────────┐ timestamp_ok ┌──────┐
//  │ Idle │─────▶│ Status │─────────────────▶│ Timestamp │─────────────▶│ Data │
//  └──────┘      └────────┘                  └───────────┘              └──────┘
//   ▲  │          │  │  │ status_data (SCIP 1.1 G/MS "0": no timestamp, no sums) ▲
//   │  │          │  │  └───────────────────────────────────────────────────────┘
//   │  │          │  │ status_info (VV/PP/II "00")  ┌──────┐ info_end ──▶ Idle
//   │  │          │  └─────────────────────────────▶│ Info │
//   │  │          │ status_only (acks, BM/QT/RS/SCIP2.0, any error status)
//   │  │          ▼                                  Data ── scan, truncated ──▶ Idle
//   │  │     ┌─────────┐ reply_end ──▶ Idle
//   │  │     │ Trailer │
//   │  │     └─────────┘
//   │  │ garbage   ┌────────┐ resync_echo ──▶ Status
//   │  └──────────▶│ Resync │
//   └─ resync_end ─└────────┘◀── status_bad, timestamp_bad, bad_sum, data_bad,
//                                trailer_bad, info_bad
//   A fresh echo where a reply's next line should be (the reply was cut off):
//   status_cut, timestamp_cut, cut_off (Data), trailer_cut, info_cut ──▶ Status
//
// Bad input is reported (Listener::error), counted by kind and never turned
// into a value: a scan with a bad block sum, a bad character, too many or too
// few values is dropped whole; the consumer only ever sees complete scans.
// Range values below 20 mm are the sensor's error codes: kept as received and
// marked invalid (Scan::valid).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "machines/scip/scip_protocol.hpp"
#include "runtime/machine.hpp"
#include "runtime/ring.hpp"

namespace ugv::scip {

enum class ErrorKind : uint8_t {
  Sum,      // a line's sum character does not match its bytes
  Status,   // the sensor refused or failed the command (status not 00/99/…)
  Framing,  // the reply's structure is broken (see Framing)
};

enum class Framing : uint8_t {
  None,
  Garbage,    // a line between replies that is no echo
  Overlong,   // a line longer than its kind allows (also: a lost LF)
  Truncated,  // the reply ended before all its values arrived
  CutOff,     // a fresh echo arrived where the reply's next line should be
  Status,     // the status line has a length no status has, or is missing
  Timestamp,  // the timestamp line has the wrong length or a bad character
  Block,      // a data line too short to hold data, or after a short block
  Character,  // a data character outside 0x30..0x6F
  Value,      // a decoded range that does not fit 16 bits
  Count,      // more values than the echo's step range asks for
  Echo,       // data follow an echo whose step range the sensor cannot send
  Trailer,    // a line where the reply's empty line should be
  Info,       // a VV/PP/II line without its ';' and sum
};

const char* error_kind_name(ErrorKind kind);
const char* framing_name(Framing framing);

// The parameters a reply repeats from its command.
struct Echo {
  Command command = Command::None;
  uint16_t first_step = 0;
  uint16_t last_step = 0;
  uint8_t cluster = 0;
  uint8_t scan_interval = 0;
  // MD/MS: the number of scans asked for in the acknowledgement, the number
  // still to come in each data reply (0 in continuous mode).
  uint8_t scans = 0;
};

// A complete scan, valid in every part (a scan with any error is never passed on).
struct Scan {
  Echo echo;
  Protocol protocol = Protocol::Scip20;
  Status status;
  bool has_timestamp = false;  // SCIP 1.1 replies carry none
  uint32_t timestamp_ms = 0;   // the sensor's 24-bit millisecond timer at step 0
  uint32_t reply_tick = 0;     // node base tick at which the reply's first byte was taken in
  uint64_t reply_offset = 0;   // offset of the reply's first byte in the parser's input
  uint16_t count = 0;  // values in range_mm, one per cluster of steps
  // Distances in mm; a value below kMinRange_mm is the sensor's error code for
  // that step, kept as sent (valid() is false for it). They lie in the parser's
  // range array, which the next scan overwrites: like the Scan itself, valid
  // during the listener call only (a copy of a Scan does not copy them).
  const uint16_t* range_mm = nullptr;

  bool valid(uint16_t i) const { return i < count && range_mm[i] >= kMinRange_mm; }
  // Values that are error codes (counted on demand: the decoder does not pay for it).
  uint16_t invalid_count() const {
    uint16_t n = 0;
    for (uint16_t i = 0; i < count; ++i) n = static_cast<uint16_t>(n + (range_mm[i] < kMinRange_mm ? 1 : 0));
    return n;
  }
  // The first step of the cluster that value i stands for.
  uint16_t step(uint16_t i) const {
    return static_cast<uint16_t>(echo.first_step + i * (echo.cluster == 0 ? 1 : echo.cluster));
  }
};

// A complete reply that carries no scan (acknowledgements, BM, QT, RS,
// SCIP2.0, VV/PP/II), with a status that means success.
struct Reply {
  Echo echo;
  Protocol protocol = Protocol::Scip20;
  Status status;
  uint8_t info_lines = 0;  // VV/PP/II: lines passed to Listener::info_line
  uint32_t reply_tick = 0;
  uint64_t reply_offset = 0;
};

struct Error {
  ErrorKind kind = ErrorKind::Framing;
  Framing framing = Framing::None;  // for ErrorKind::Framing
  Command command = Command::None;  // the reply it belongs to (None between replies)
  Protocol protocol = Protocol::Scip20;
  Status status;                    // for ErrorKind::Status
  // Offset of the first byte of the line in which the error was found.
  uint64_t offset = 0;
};

// Where decoded replies go. Each function may be null. They are called from
// inside the parser's evaluation of the LF that completes the line: they must
// be short (copy or pack, do not block) and must not feed this parser. The
// references are valid only during the call.
struct Listener {
  void* context = nullptr;
  void (*scan)(void* context, const Scan& scan) = nullptr;
  void (*reply)(void* context, const Reply& reply) = nullptr;
  void (*error)(void* context, const Error& error) = nullptr;
  // One checked VV/PP/II line without its ";sum" (e.g. "DMIN:20").
  void (*info_line)(void* context, const uint8_t* text, uint8_t length) = nullptr;
};

struct ParserCounters {
  uint32_t replies = 0;  // Listener::reply calls
  uint32_t scans = 0;    // Listener::scan calls
  uint32_t sum_errors = 0;
  uint32_t status_errors = 0;
  uint32_t framing_errors = 0;
  uint32_t errors() const { return sum_errors + status_errors + framing_errors; }
};

class ScipParserCore;

enum class ParserState : uint8_t { Idle, Status, Trailer, Timestamp, Data, Info, Resync };
enum class ParserEdge : uint8_t {
  echo,
  garbage,
  resync_echo,
  resync_end,
  status_only,
  status_info,
  status_timestamp,
  status_data,
  status_bad,
  status_cut,
  reply_end,
  trailer_bad,
  trailer_cut,
  timestamp_ok,
  timestamp_bad,
  timestamp_cut,
  scan,
  truncated,
  bad_sum,
  data_bad,
  cut_off,
  info_end,
  info_bad,
  info_cut,
};

// The parser machine. It decodes the values of a scan into a range array that
// its owner lends it, so that a node handing each scan on at once (the gps_lrf
// node: into the CAN scan it submits) has the ranges decoded once, in place,
// and keeps one 1.5 KiB array instead of two. ScipParser below brings its own.
class ScipParserCore : public rt::EventMachine<ScipParserCore, ParserState, ParserEdge, uint8_t> {
 public:
  using State = ParserState;
  using E = ParserEdge;
  static constexpr const char* kName = "scip.parser";
  static constexpr const char* kStateNames[] = {"Idle", "Status", "Trailer", "Timestamp",
                                                "Data", "Info",   "Resync"};
  static constexpr rt::Edge<State, E> kTable[] = {
      {E::echo, State::Idle, State::Status, "echo"},
      {E::garbage, State::Idle, State::Resync, "garbage"},
      {E::resync_echo, State::Resync, State::Status, "resync_echo"},
      {E::resync_end, State::Resync, State::Idle, "resync_end"},
      {E::status_only, State::Status, State::Trailer, "status_only"},
      {E::status_info, State::Status, State::Info, "status_info"},
      {E::status_timestamp, State::Status, State::Timestamp, "status_timestamp"},
      {E::status_data, State::Status, State::Data, "status_data"},
      {E::status_bad, State::Status, State::Resync, "status_bad"},
      {E::status_cut, State::Status, State::Status, "status_cut"},
      {E::reply_end, State::Trailer, State::Idle, "reply_end"},
      {E::trailer_bad, State::Trailer, State::Resync, "trailer_bad"},
      {E::trailer_cut, State::Trailer, State::Status, "trailer_cut"},
      {E::timestamp_ok, State::Timestamp, State::Data, "timestamp_ok"},
      {E::timestamp_bad, State::Timestamp, State::Resync, "timestamp_bad"},
      {E::timestamp_cut, State::Timestamp, State::Status, "timestamp_cut"},
      {E::scan, State::Data, State::Idle, "scan"},
      {E::truncated, State::Data, State::Idle, "truncated"},
      {E::bad_sum, State::Data, State::Resync, "bad_sum"},
      {E::data_bad, State::Data, State::Resync, "data_bad"},
      {E::cut_off, State::Data, State::Status, "cut_off"},
      {E::info_end, State::Info, State::Idle, "info_end"},
      {E::info_bad, State::Info, State::Resync, "info_bad"},
      {E::info_cut, State::Info, State::Status, "info_cut"},
  };
  // Longest line kept: VV/PP/II lines run to about 70 characters.
  static constexpr uint8_t kLineCapacity = 128;

  // `ranges` receives the values of every scan (Scan::range_mm points into it).
  explicit ScipParserCore(uint16_t (&ranges)[kMaxReturns], const char* instance_name = nullptr)
      : EventMachine(instance_name, State::Idle), ranges_(ranges) {
    scan_.range_mm = ranges_;
  }
  ScipParserCore(const ScipParserCore&) = delete;
  ScipParserCore& operator=(const ScipParserCore&) = delete;

  void connect(const Listener& listener) { listener_ = listener; }
  const Listener& listener() const { return listener_; }

  // The per-byte path, inline: a byte that continues a line is stored; the
  // first byte of a line, its LF and an overflow go out of line.
  void on_item(uint8_t byte) {
    if (byte != '\n' && len_ < cap_) {
      line_[len_++] = byte;
      return;
    }
    line_event(byte);
  }
  using EventMachine::feed;
  // Feeds bytes one by one (exactly as the same bytes fed singly).
  void feed(const uint8_t* bytes, size_t n) {
    for (size_t i = 0; i < n; ++i) feed(bytes[i]);
  }

  // The line-at-a-time input (the gps_lrf node's): at every release, up to
  // `budget` bytes from `ring`, the bytes set_inbox(ring, budget) would take,
  // with the same lines, events and transitions. A byte that only continues a
  // line changes no state and is no evaluation here: the bytes of a line are
  // copied from the ring's storage in one loop that stops at the LF (no call,
  // no evaluation per byte).
  // Each byte that begins a line, ends it or overflows it is an evaluation of
  // its own, exactly as on_item() (so a transition never shares one). Use
  // either this or set_inbox(), not both.
  template <size_t N>
  void set_ring(rt::Ring<uint8_t, N>* ring, uint16_t budget) {
    ring_ = ring;
    ring_budget_ = budget;
    drain_ = ring == nullptr ? nullptr : &ScipParserCore::drain_ring<N>;
  }
  // Bytes taken through set_ring(), and releases that took their whole budget.
  uint32_t ring_bytes() const { return ring_bytes_; }
  uint32_t ring_budget_exhausted() const { return ring_budget_exhausted_; }

  // Every release: the ring of set_ring(), if any.
  void on_release() {
    if (drain_ != nullptr) drain_(*this, ring_, ring_budget_);
  }

  const ParserCounters& counters() const { return counters_; }
  // Scans whose values the parser has begun to decode into the range array
  // (counted before the first value is written): an owner that lends the
  // array on, as the gps_lrf node does, tells by it whether the values of the
  // scan it lent are still there.
  uint32_t scans_begun() const { return scans_begun_; }
  // Called when a scan's values are about to be decoded into the range array
  // (at its status line, before the first value is written): an owner that has
  // lent the array on takes it back here. It must not feed this parser.
  void set_reuse_hook(void (*hook)(void* context), void* context) {
    reuse_hook_ = hook;
    reuse_context_ = context;
  }
  uint64_t bytes() const { return line_offset_ + len_ + dropped_; }
  // The line's bit rate has changed: the bytes of the unfinished line came at
  // the old rate (noise, or at best a line's head the sensor will not finish)
  // and are dropped, uncounted; the next byte begins a line, judged in the
  // current state as usual (a fresh echo resynchronises any reply).
  void restart_line();
  // True if the input so far ends inside a reply or inside a line between
  // replies (what a reader at the end of a file reports as cut off), and where
  // that unfinished part began.
  bool unfinished() const;
  uint64_t unfinished_offset() const;

 private:
  template <size_t N>
  static void drain_ring(ScipParserCore& self, void* ring, uint16_t budget) {
    self.take(*static_cast<rt::Ring<uint8_t, N>*>(ring), budget);
  }
  template <class R>
  void take(R& ring, uint16_t budget);

  void line_event(uint8_t byte);
  void end_of_line();
  void overlong();
  void idle_line(uint8_t n, uint64_t offset);
  void resync_line(uint8_t n, uint64_t offset);
  void status_line(uint8_t n, uint64_t offset);
  void timestamp_line(uint8_t n, uint64_t offset);
  void data_line(uint8_t n, uint64_t offset);
  void info_line(uint8_t n, uint64_t offset);
  void trailer_line(uint8_t n, uint64_t offset);

  bool begin_data(bool has_timestamp, uint64_t offset);
  // The line read as an echo, whole or (between replies) as its end.
  bool line_is_echo(uint8_t n, bool allow_suffix, Echo& echo, uint8_t& start) const;
  void begin_reply(const Echo& echo, uint64_t offset);
  // A fresh echo arrived inside the reply: report the old one cut off, start the new.
  void cut_by_echo(const Echo& echo, uint64_t offset, E edge);
  bool try_cut(uint8_t n, uint64_t offset, E edge);
  void report(ErrorKind kind, Framing framing, uint64_t offset);
  void emit_reply();
  void set_capacity();

  Listener listener_;
  ParserCounters counters_;
  void* ring_ = nullptr;
  void (*drain_)(ScipParserCore& self, void* ring, uint16_t budget) = nullptr;
  uint16_t ring_budget_ = 0;
  uint32_t ring_bytes_ = 0;
  uint32_t ring_budget_exhausted_ = 0;
  // The line being read: its offset in the input (bytes are counted per line,
  // not per byte), its bytes, and those of an overlong line ignored to its LF.
  uint64_t line_offset_ = 0;
  uint32_t line_tick_ = 0;
  uint32_t dropped_ = 0;
  uint8_t len_ = 0;
  uint8_t cap_ = 0;  // 0 until a line's first byte sets the capacity of the state
  bool dropping_ = false;
  uint8_t line_[kLineCapacity];

  // The reply being read.
  Echo echo_;
  Protocol protocol_ = Protocol::Scip20;
  Status status_;
  bool failed_ = false;  // its status error was reported already
  uint8_t info_lines_ = 0;
  uint32_t reply_tick_ = 0;
  uint64_t reply_offset_ = 0;

  // Decoding of its data blocks; a value may continue on the next block.
  uint8_t width_ = 3;
  bool sums_ = true;
  bool short_block_ = false;  // a block shorter than 64 must be the last
  uint8_t pending_chars_ = 0;
  uint32_t pending_value_ = 0;
  uint16_t expected_ = 0;
  uint32_t scans_begun_ = 0;
  void (*reuse_hook_)(void* context) = nullptr;
  void* reuse_context_ = nullptr;
  uint16_t* ranges_;
  Scan scan_;
};

template <class R>
void ScipParserCore::take(R& ring, uint16_t budget) {
  uint16_t taken = 0;
  bool evaluated = false;
  while (taken < budget) {
    const uint8_t* p = nullptr;
    size_t run = ring.peek(p);
    if (run == 0) break;
    if (run > static_cast<size_t>(budget - taken)) run = budget - taken;
    // Bytes that continue the line, up to its capacity: a copy that stops at
    // the first LF (no call, no evaluation per byte).
    const size_t room = static_cast<size_t>(cap_ - len_);
    const size_t limit = run < room ? run : room;
    const void* lf = std::memchr(p, '\n', limit);
    const size_t i = lf != nullptr ? static_cast<size_t>(static_cast<const uint8_t*>(lf) - p) : limit;
    std::memcpy(line_ + len_, p, i);
    len_ = static_cast<uint8_t>(len_ + i);
    if (i == run) {
      ring.drop(i);
      taken = static_cast<uint16_t>(taken + i);
      continue;
    }
    // A byte that begins, ends or overflows a line: one evaluation, as in
    // on_item(). The ring is brought up to date first (a listener may run).
    const uint8_t byte = p[i];
    ring.drop(i + 1);
    taken = static_cast<uint16_t>(taken + i + 1);
    this->evaluate([this, byte] { line_event(byte); });
    evaluated = true;
  }
  ring_bytes_ += taken;
  if (taken == budget) ++ring_budget_exhausted_;
  // This runs inside the release's own evaluation (on_release), which must
  // not report the last line's transition a second time: an empty evaluation
  // leaves it with none.
  if (evaluated) this->evaluate([] {});
}

// The parser with a range array of its own (host tools, tests, a node that
// does not forward scans at once).
class ScipParser final : public ScipParserCore {
 public:
  // The base is given the array before it is constructed: it keeps its
  // address only, and nothing reads it before the first scan.
  explicit ScipParser(const char* instance_name = nullptr) : ScipParserCore(ranges_, instance_name) {}

 private:
  uint16_t ranges_[kMaxReturns];
};

}  // namespace ugv::scip
