#pragma once
// ScanReceiver: assembles laser scans from scan_begin / scan_data / scan_end frames
// (framing: scan_codec.hpp) and delivers each complete scan, as one fixed-size
// LaserScan, to its consumer. A scan with any doubt about it is dropped whole and the
// reason counted — a scan is never delivered with a range missing or shifted.
//
//            open (valid scan_begin)
//   ┌──────┐ ──────────────────────▶ ┌───────────┐ ──┐ restart: scan_begin while a scan
//   │ Idle │                          │ Receiving │   │ is open (that scan is dropped,
//   └──────┘ ◀────────────────────── └───────────┘ ◀─┘ the next one opened)
//      ▲      complete (scan_end: id, count, CRC all agree) → delivered
//      │      drop     (gap, foreign frame, bad count or CRC, malformed frame)
//      └───── timeout  (no scan frame for timeout_ticks while open)
//
// Data frames inside a scan are not transitions (there are ~150 per scan); they
// update the running CRC and decode their ranges as they arrive, so no stream buffer
// is kept and each frame costs a bounded few microseconds.
//
// Frames arrive by feed() (e.g. from a CanRx handler: attach()) or from an inbox. The
// machine must also run in a slot for the timeout to be seen.
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_rx.hpp"
#include "machines/can/scan_codec.hpp"
#include "runtime/machine.hpp"

namespace ugv::can {

enum class ScanRxState : uint8_t { Idle, Receiving };
enum class ScanRxEdge : uint8_t { open, restart, complete, drop, timeout };

enum class ScanDrop : uint8_t {
  missing_index,     // a data frame's index is not the next one, or scan_end came early
  wrong_count,       // scan_end's count differs from scan_begin's, or too many data frames
  bad_crc,           // the stream's CRC-32 differs from scan_end's
  other_scan,        // a data frame or scan_end of another scan id
  begin_while_open,  // a scan_begin arrived before this scan's scan_end
  malformed,         // a frame of the scan with the wrong length
  timeout,           // the scan stopped arriving
};
inline constexpr uint8_t kScanDropReasons = 7;
inline constexpr const char* kScanDropNames[kScanDropReasons] = {
    "missing_index", "wrong_count", "bad_crc", "other_scan", "begin_while_open", "malformed", "timeout"};

using ScanSink = void (*)(void* context, const LaserScan& scan);

class ScanReceiver final : public rt::EventMachine<ScanReceiver, ScanRxState, ScanRxEdge, CanFrame> {
 public:
  using State = ScanRxState;
  using E = ScanRxEdge;
  static constexpr const char* kName = "can.scan_receiver";
  static constexpr const char* kStateNames[] = {"Idle", "Receiving"};
  static constexpr rt::Edge<State, E> kTable[] = {
      {E::open, State::Idle, State::Receiving, "open"},
      {E::restart, State::Receiving, State::Receiving, "restart"},
      {E::complete, State::Receiving, State::Idle, "complete"},
      {E::drop, State::Receiving, State::Idle, "drop"},
      {E::timeout, State::Receiving, State::Idle, "timeout"},
  };
  static constexpr uint32_t kDefaultTimeoutTicks = 100;

  explicit ScanReceiver(const char* instance_name = nullptr)
      : EventMachine(instance_name, State::Idle) {}

  void set_sink(ScanSink sink, void* context) {
    sink_ = sink;
    sink_context_ = context;
  }
  void set_timeout(uint32_t ticks) { timeout_ticks_ = ticks; }
  // Registers for the three scan ids with a CanRx (frames then come by feed()).
  bool attach(CanRx& rx);
  static void on_frame(void* self, const CanFrame& frame) {
    static_cast<ScanReceiver*>(self)->feed(frame);
  }

  void on_item(const CanFrame& frame);
  void on_release();

  // The scan being assembled, or after `complete` the one just delivered (valid
  // until the next scan_begin).
  const LaserScan& scan() const { return scan_; }
  uint32_t scans_delivered() const { return delivered_; }
  uint32_t scans_dropped() const;
  uint32_t dropped(ScanDrop reason) const { return drops_[static_cast<uint8_t>(reason)]; }
  // Frames that belong to no open scan (data or end while idle) and begins that do
  // not describe a scan this receiver can hold.
  uint32_t orphan_frames() const { return orphans_; }
  uint32_t malformed_begins() const { return bad_begins_; }

 private:
  bool begin_valid(const CanFrame& f) const;
  void open_scan(const CanFrame& f);
  void data(const CanFrame& f);
  void end(const CanFrame& f);
  void drop_scan(ScanDrop reason);

  LaserScan scan_{};
  ScanSink sink_ = nullptr;
  void* sink_context_ = nullptr;
  uint32_t timeout_ticks_ = kDefaultTimeoutTicks;
  uint32_t last_frame_tick_ = 0;
  // Assembly of the open scan.
  uint16_t frames_expected_ = 0;
  uint16_t frames_received_ = 0;
  uint16_t decoded_ = 0;
  uint8_t carry_[2] = {};  // stream bytes of a triplet begun in the frame before
  uint8_t carry_count_ = 0;
  uint32_t crc_state_ = 0;
  uint32_t delivered_ = 0;
  uint32_t drops_[kScanDropReasons] = {};
  uint32_t orphans_ = 0;
  uint32_t bad_begins_ = 0;
};

}  // namespace ugv::can
