#pragma once
// ScipDriver: polled (once per release of its slot). Brings a URG-04LX up and
// keeps its scans coming: probes the protocol with QT (which also stops a scan
// stream left running), switches a SCIP 1.1 sensor to SCIP 2.0, moves the
// RS-232 line to the configured bit rate (SS), turns the laser on (BM), then
// asks for scans — MD/MS once (continuous) or GD/GS once per period. It reads
// the sensor only through the parser it is connected to (replies, status
// errors, scans, and the parser's byte count for stalls), writes commands
// through a ByteSink and sets the board's UART rate through a BitrateSink.
//
//  (command sent on entering the state, on every edge into it, in brackets;
//  the two retries are edges from a state to itself, so they send it again)
//                                answers_v1, probe_silent
//  ┌───────┐ start ┌───────┐ ────────────────────────────────▶ ┌───────────┐
//  │ Start │──────▶│ Probe │                                   │  Switch   │
//  └───────┘       │ [QT]  │ ─────────────────┐                │ [SCIP2.0] │
//                  └───────┘                  │                └───────────┘
//                      │      answers_v2_ss   ▼     switched_ss   │    │
//                      │                 ┌─────────┐ ◀────────────┘    │
//                      │                 │ Bitrate │                   │
//                      │                 │  [SS]   │                   │
//                      │                 └─────────┘                   │
//                      │  bitrate_changed: │     │ bitrate_already     │
//                      │  the UART follows ▼     │ ("03"),             │
//                      │            ┌────────┐   │ bitrate_refused     │
//                      │            │ Settle │   │ (the rate stays)    │
//                      │            └────────┘   │                     │
//                      │ answers_v2   │ settled  │                     │ switched
//                      ▼              ▼          ▼                     │
//                 ┌─────────┐ ◀────────────────────────────────────────┘
//   laser_retry ─▶│ LaserOn │
//                 │  [BM]   │
//                 └─────────┘
//                      │ laser_on
//                      ▼
//                 ┌───────────┐ md_accepted     ┌───────────┐
// request_retry ─▶│  Request  │────────────────▶│ Streaming │
//                 │ [MD/MS or │ ◀───────────────└───────────┘
//                 │  GD/GS]   │  md_done: a finite MD run is over
//                 └───────────┘
//                   │     ▲
//           gd_scan ▼     │ gd_next: the period is over
//                 ┌────────┐
//                 │ GdWait │
//                 └────────┘
//
//  switch_fault, bitrate_fault, laser_fault,  ┌───────────┐ reset_done: the UART back to
//  request_fault, stream_fault ──────────────▶│ Resetting │   the power-on rate
//                                             │   [RS]    │ reset_timeout: the UART to the
//                                             └───────────┘   next rate of the hunt ──▶ Probe
//
// Bit rate. SS is sent after the protocol probe when a rate other than the
// power-on rate is configured. "00" (changed): the sensor answers at the new
// rate from then on, so the board's UART follows and the driver waits
// bitrate_settle_ticks before the next command (Hokuyo's own library waits a
// revolution after SS). "03" (already at that rate) needs no change; any other
// status (01/02 a rate the sensor does not take, 04 not for this model) leaves
// the line where it is, slower but working. RS returns the sensor to its
// power-on rate, so after an answered RS the UART goes back there too.
//
// The hunt. A node that restarts finds its UART at the power-on rate while the
// sensor may still be at the one the node set before (or at any other, set by
// someone else); it then answers nothing the node can read. An unanswered RS
// means exactly that the rate is in doubt, so reset_timeout moves the UART to
// the next rate of the order: the power-on rate (where a sensor power-cycled or
// reset is), the configured rate (where a restarted node left it), then the
// other URG-04LX rates; the first valid answer ends the hunt, and the next
// hunt starts from the front again. One rate costs a probe, a blind SCIP2.0
// and an RS, each unanswered (3 · stall_ticks, or 3 · reply_timeout_ticks if
// the sensor keeps streaming). Each probe begins with an LF, which ends any
// partial line the sensor holds (bytes at a wrong rate, or a command cut by a
// restart), so that the QT is read as a line of its own; and at each change of
// rate the parser drops its unfinished line, which came at the old rate.
//
// Faults, each counted by kind (DriverFaults): a stall (no byte for
// stall_ticks while one is due), an unanswered command (reply_timeout_ticks),
// a garbled sensor (garbled_limit bad replies in a row: sum or framing errors
// or refusing statuses). Each leads to RS and the start-up again. A refusing
// status on BM or the scan request is retried until the sensor counts as
// garbled.
#include <cstddef>
#include <cstdint>

#include "machines/scip/scip_parser.hpp"
#include "machines/scip/scip_protocol.hpp"
#include "runtime/machine.hpp"
#include "runtime/ring.hpp"

namespace ugv::scip {

// Where command bytes go (the board's UART transmit ring, usually). `write`
// returns false if it cannot take all `n` bytes now; the driver counts that and
// relies on its timeouts to try again.
struct ByteSink {
  void* context = nullptr;
  bool (*write)(void* context, const uint8_t* bytes, size_t n) = nullptr;
};

// A sink into a ring that the board's UART transmit interrupt drains. A command
// line goes in whole or not at all (the driver is the ring's only producer).
template <size_t N>
ByteSink ring_sink(rt::Ring<uint8_t, N>& ring) {
  return ByteSink{&ring, [](void* context, const uint8_t* bytes, size_t n) {
                    auto& r = *static_cast<rt::Ring<uint8_t, N>*>(context);
                    if (N - r.size() < n) return false;
                    for (size_t i = 0; i < n; ++i) r.push(bytes[i]);
                    return true;
                  }};
}

// Where the driver sets the bit rate of the board's UART to the sensor
// (receiver and transmitter alike). Called during the driver's release, and
// never while a command line is still waiting in the transmit ring: the one
// that follows the call goes out at the rate just set.
struct BitrateSink {
  void* context = nullptr;
  void (*set)(void* context, uint32_t bitrate) = nullptr;
};

// Receives every complete scan (see Listener for the calling rules).
struct ScanConsumer {
  void* context = nullptr;
  void (*scan)(void* context, const Scan& scan) = nullptr;
};

struct DriverConfig {
  // MD/MS: requested once, scans then arrive every 100 ms·(scan_interval+1);
  // GD/GS: requested again gd_period_ticks after each request.
  ScanRequest request;
  uint32_t gd_period_ticks = 100;
  // Must exceed the time between two scans (100 ms·(scan_interval+1) for MD).
  uint32_t stall_ticks = 300;
  uint32_t reply_timeout_ticks = 1000;
  uint8_t garbled_limit = 3;
  // The RS-232 bit rate to run at, one of kBitrates; 0, the power-on rate or
  // any other value: no SS (the line stays at the rate the sensor is found at).
  // 750000 carries a full MD scan (2137 bytes, 28 ms) every revolution; 115200
  // (185 ms a scan) every other one.
  uint32_t bitrate = 750000;
  // The sensor's rate after power-on and after RS, where the UART starts.
  uint32_t power_on_bitrate = kPowerOnBitrate;
  uint32_t bitrate_settle_ticks = 100;
};

struct DriverFaults {
  uint32_t stalls = 0;            // resets: no byte arrived while one was due
  uint32_t unanswered = 0;        // resets: a command got no answer in time
  uint32_t garbled = 0;           // resets: garbled_limit bad replies in a row
  uint32_t status_errors = 0;     // replies whose status refused a command
  uint32_t bad_replies = 0;       // replies with a sum or framing error
  uint32_t resets = 0;            // RS sent
  uint32_t reset_unanswered = 0;  // RS got no answer: start-up went on regardless
  uint32_t silent_probes = 0;     // QT got no answer: SCIP2.0 sent blind
  uint32_t write_refused = 0;     // command lines the sink did not take
  uint32_t bitrate_refused = 0;   // SS refused: the line stayed at its rate
  uint32_t bitrate_hunts = 0;     // reset_timeout moved the UART to another rate
};

class ScipDriver;

enum class DriverState : uint8_t {
  Start,
  Probe,
  Switch,
  Bitrate,
  Settle,
  LaserOn,
  Request,
  Streaming,
  GdWait,
  Resetting
};

class ScipDriver final : public rt::PolledMachine<ScipDriver, DriverState> {
 public:
  using State = DriverState;
  static constexpr const char* kName = "scip.driver";
  static constexpr const char* kStateNames[] = {"Start",   "Probe",   "Switch",    "Bitrate", "Settle",
                                                "LaserOn", "Request", "Streaming", "GdWait",  "Resetting"};
  static const rt::Rule<ScipDriver, State> kTable[25];
  static const rt::StateActions<ScipDriver, State> kStateActions[6];

  explicit ScipDriver(const DriverConfig& config = DriverConfig{}, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Start), config_(config), line_bitrate_(config.power_on_bitrate) {}

  // Takes the parser's output (replaces its listener), the line to the sensor
  // and the control of its bit rate (none: the UART stays as the board set it,
  // and so must the sensor).
  void connect(ScipParserCore& parser, const ByteSink& sink, const BitrateSink& bitrate = BitrateSink{});
  void set_scan_consumer(const ScanConsumer& consumer) { consumer_ = consumer; }

  const DriverConfig& config() const { return config_; }
  const DriverFaults& faults() const { return faults_; }
  uint32_t scans() const { return scans_; }
  // The sensor answered in SCIP 1.1 at least once since start-up.
  bool found_scip11() const { return found_scip11_; }
  // The rate the board's UART was last set to (the power-on rate before the
  // first release).
  uint32_t line_bitrate() const { return line_bitrate_; }

  void on_release();

 private:
  static void on_scan(void* context, const Scan& scan);
  static void on_reply(void* context, const Reply& reply);
  static void on_error(void* context, const Error& error);

  // Conditions.
  bool always() { return true; }
  bool answered_v2() { return answered(Command::QT) && response_protocol_ == Protocol::Scip20; }
  bool answered_v1() { return answered(Command::QT) && response_protocol_ == Protocol::Scip11; }
  bool answered_v2_set_rate() { return answered_v2() && switching(); }
  bool switched() { return answered(Command::Scip20); }
  bool switched_set_rate() { return switched() && switching(); }
  bool bitrate_changed() { return answered(Command::SS) && response_ok_ && response_status_.is("00"); }
  bool bitrate_already() { return answered(Command::SS) && response_ok_ && !response_status_.is("00"); }
  bool bitrate_refused() { return answered(Command::SS) && !response_ok_; }
  bool settled() { return now() - settle_from_tick_ >= config_.bitrate_settle_ticks; }
  bool laser_ok() { return answered(Command::BM) && response_ok_; }
  bool laser_refused() { return answered(Command::BM) && !response_ok_; }
  bool md_accepted() { return continuous() && answered(awaited_) && response_ok_; }
  bool request_refused() { return answered(awaited_) && !response_ok_; }
  bool gd_scan() { return !continuous() && scan_seq_ != handled_scan_seq_; }
  bool md_done();
  bool gd_due() { return now() - sent_tick_ >= config_.gd_period_ticks; }
  bool reset_answered() { return answered(Command::RS); }
  bool stalled();
  bool unanswered() { return now() - sent_tick_ >= config_.reply_timeout_ticks; }
  bool garbled() { return consecutive_bad_ >= config_.garbled_limit; }
  bool fault() { return garbled() || stalled() || unanswered(); }
  bool stream_fault() { return garbled() || stalled(); }
  bool reset_silent() { return stalled() || unanswered(); }

  // Actions of the rules.
  void open_line();
  void count_silent_probe();
  void change_bitrate();
  void count_bitrate_refused() { ++faults_.bitrate_refused; }
  void after_reset();
  void after_silent_reset();
  // Entry actions: each state's command.
  void send_probe();
  void send_switch() { send(Command::Scip20); }
  void send_bitrate() { send(Command::SS); }
  void send_laser() { send(Command::BM); }
  void send_request();
  void send_reset();

  bool continuous() const {
    return config_.request.command == Command::MD || config_.request.command == Command::MS;
  }
  // A rate to switch to is configured.
  bool switching() const {
    return config_.bitrate != config_.power_on_bitrate && is_bitrate(config_.bitrate);
  }
  bool answered(Command c) const { return response_seq_ != handled_seq_ && response_cmd_ == c; }
  uint32_t now() { return current_release().tick; }
  // `fresh_line`: an LF first, ending whatever partial line the sensor holds.
  void send(Command c, bool fresh_line = false);
  void write_line(const uint8_t* bytes, size_t n);
  void set_line_bitrate(uint32_t bitrate);
  // The i-th rate of the hunt's order, 0 past its end.
  uint32_t hunt_rate(uint8_t i) const;

  DriverConfig config_;
  DriverFaults faults_;
  ScipParserCore* parser_ = nullptr;
  ByteSink sink_;
  BitrateSink bitrate_;
  ScanConsumer consumer_;
  uint32_t line_bitrate_;
  uint32_t settle_from_tick_ = 0;
  uint8_t hunt_ = 0;  // next position in the hunt's order

  // Input activity: the parser's byte count seen at the last release.
  uint64_t bytes_seen_ = 0;
  uint32_t last_byte_tick_ = 0;
  // The command whose answer is awaited and when it was sent.
  Command awaited_ = Command::None;
  uint32_t sent_tick_ = 0;

  // Written by the parser's listener (between releases), read by the rules.
  uint32_t response_seq_ = 0;
  uint32_t handled_seq_ = 0;
  Command response_cmd_ = Command::None;
  Protocol response_protocol_ = Protocol::Scip20;
  Status response_status_;
  bool response_ok_ = false;
  uint32_t scan_seq_ = 0;
  uint32_t handled_scan_seq_ = 0;
  uint8_t last_remaining_ = 0;
  uint16_t scans_since_request_ = 0;
  uint8_t consecutive_bad_ = 0;
  uint32_t scans_ = 0;
  bool found_scip11_ = false;
};

inline constexpr rt::Rule<ScipDriver, DriverState> ScipDriver::kTable[25] = {
    {State::Start, State::Probe, "start", &ScipDriver::always, &ScipDriver::open_line},
    {State::Probe, State::Bitrate, "answers_v2_ss", &ScipDriver::answered_v2_set_rate, nullptr},
    {State::Probe, State::LaserOn, "answers_v2", &ScipDriver::answered_v2, nullptr},
    {State::Probe, State::Switch, "answers_v1", &ScipDriver::answered_v1, nullptr},
    {State::Probe, State::Switch, "probe_silent", &ScipDriver::fault, &ScipDriver::count_silent_probe},
    {State::Switch, State::Bitrate, "switched_ss", &ScipDriver::switched_set_rate, nullptr},
    {State::Switch, State::LaserOn, "switched", &ScipDriver::switched, nullptr},
    {State::Switch, State::Resetting, "switch_fault", &ScipDriver::fault, nullptr},
    {State::Bitrate, State::Settle, "bitrate_changed", &ScipDriver::bitrate_changed, &ScipDriver::change_bitrate},
    {State::Bitrate, State::LaserOn, "bitrate_already", &ScipDriver::bitrate_already, nullptr},
    {State::Bitrate, State::LaserOn, "bitrate_refused", &ScipDriver::bitrate_refused,
     &ScipDriver::count_bitrate_refused},
    {State::Bitrate, State::Resetting, "bitrate_fault", &ScipDriver::fault, nullptr},
    {State::Settle, State::LaserOn, "settled", &ScipDriver::settled, nullptr},
    {State::LaserOn, State::Request, "laser_on", &ScipDriver::laser_ok, nullptr},
    {State::LaserOn, State::Resetting, "laser_fault", &ScipDriver::fault, nullptr},
    {State::LaserOn, State::LaserOn, "laser_retry", &ScipDriver::laser_refused, nullptr},
    {State::Request, State::Streaming, "md_accepted", &ScipDriver::md_accepted, nullptr},
    {State::Request, State::GdWait, "gd_scan", &ScipDriver::gd_scan, nullptr},
    {State::Request, State::Resetting, "request_fault", &ScipDriver::fault, nullptr},
    {State::Request, State::Request, "request_retry", &ScipDriver::request_refused, nullptr},
    {State::Streaming, State::Request, "md_done", &ScipDriver::md_done, nullptr},
    {State::Streaming, State::Resetting, "stream_fault", &ScipDriver::stream_fault, nullptr},
    {State::GdWait, State::Request, "gd_next", &ScipDriver::gd_due, nullptr},
    {State::Resetting, State::Probe, "reset_done", &ScipDriver::reset_answered, &ScipDriver::after_reset},
    {State::Resetting, State::Probe, "reset_timeout", &ScipDriver::reset_silent,
     &ScipDriver::after_silent_reset},
};

// The rules' actions set the line up (its rate) before the command goes out.
inline constexpr rt::StateActions<ScipDriver, DriverState> ScipDriver::kStateActions[6] = {
    {State::Probe, &ScipDriver::send_probe, nullptr},
    {State::Switch, &ScipDriver::send_switch, nullptr},
    {State::Bitrate, &ScipDriver::send_bitrate, nullptr},
    {State::LaserOn, &ScipDriver::send_laser, nullptr},
    {State::Request, &ScipDriver::send_request, nullptr},
    {State::Resetting, &ScipDriver::send_reset, nullptr},
};

}  // namespace ugv::scip
