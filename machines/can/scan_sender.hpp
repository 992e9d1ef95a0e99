#pragma once
// ScanSender: puts one laser scan at a time on the bus (framing: scan_codec.hpp).
// submit() packs the ranges into the bit stream at once (so the caller's buffer is
// free again); the frames then go to CanTx a window at a time, so that a scan
// never fills the transmit queue and the GPS, compass and heartbeat frames of the
// same node always find room. The stream's CRC is taken as its data frames are
// queued, a frame's bytes at a time, so that the cost of a scan is spread over
// the releases that send it (submit() runs inside the parser's release).
//
//            start: a scan is waiting, no frame of the previous scan is still
//   ┌──────┐        queued, the queue has room → scan_begin queued
//   │ Idle │ ─────────────────────────────────────────────▶ ┌─────────┐
//   └──────┘                                                 │ Sending │ on_release: scan_data
//      ▲  ◀───────────────────────────────────────────────── └─────────┘ frames, up to the window
//      │     finish: every data frame queued → scan_end queued     │
//      └────────────────────────────────────────────────────────── ┘
//            abort: nothing could be queued for stall_ticks (the queue is stuck),
//                   or a lent scan's ranges were overwritten before they were
//                   packed; the scan's frames still queued are discarded (the
//                   receiver never sees its end frame, so it is dropped whole)
//
// Lending. lend() takes a scan whose ranges stay in the caller's array: they are
// packed into the stream as the frames that carry them are queued, so that the
// packing is spread over the sending releases like the CRC. Before each packing
// the sender asks the lease whether the array still holds this scan; once the
// lender has begun to write the next one, what is left is not sent (abort). A
// lender that knows when it will reuse its array calls pack_now() first, and
// the scan goes out whole.
//
// Why "no frame of the previous scan still queued": scan_begin has a lower id than
// scan_data, so a begin queued early would overtake the previous scan's last data
// frames in the priority queue; the receiver would drop both scans.
#include <cstdint>

#include "machines/can/can_tx.hpp"
#include "machines/can/scan_codec.hpp"
#include "runtime/machine.hpp"

namespace ugv::can {

enum class ScanSenderState : uint8_t { Idle, Sending };

class ScanSender final : public rt::PolledMachine<ScanSender, ScanSenderState> {
 public:
  using State = ScanSenderState;
  static constexpr const char* kName = "can.scan_sender";
  static constexpr const char* kStateNames[] = {"Idle", "Sending"};
  static const rt::Rule<ScanSender, State> kTable[3];

  struct Config {
    uint8_t window = 8;         // scan frames queued at most at once
    uint8_t reserve = 4;        // queue slots always left to other frames
    uint32_t stall_ticks = 200;  // abort a scan that made no progress for this long
  };

  explicit ScanSender(CanTx* tx, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Idle), tx_(tx) {}

  void configure(const Config& config) { config_ = config; }

  // Takes a scan (its scan_id is ignored: the sender numbers scans) and packs its
  // ranges at once. False if a scan is still waiting or being sent, or if the
  // scan is not well formed.
  bool submit(const LaserScan& scan);

  // Whether the lender's array still holds the lent scan's ranges.
  struct Lease {
    void* context = nullptr;
    bool (*intact)(void* context) = nullptr;
  };
  // As submit(), but the ranges are read from scan.range_mm as the frames are
  // queued, while lease.intact() holds (see Lending above).
  bool lend(const LaserScan& scan, const Lease& lease);
  // The lender needs its array back: what is left of a lent scan is packed now
  // (nothing to do for a scan packed already).
  void pack_now();

  void on_release();

  bool busy() const { return pending_ || state() == State::Sending; }
  uint8_t next_scan_id() const { return next_id_; }
  uint32_t scans_sent() const { return sent_; }
  uint32_t scans_aborted() const { return aborted_; }
  // Of those, lent scans whose ranges were overwritten before they were sent.
  uint32_t scans_overwritten() const { return overwritten_count_; }
  uint32_t scans_refused_busy() const { return refused_busy_; }
  uint32_t scans_refused_invalid() const { return refused_invalid_; }

 private:
  bool can_start();
  bool all_data_queued();
  bool gave_up();
  void send_begin();
  void send_end();
  void abandon();
  bool room() const;
  bool queue(const CanFrame& frame);
  bool take(const LaserScan& scan);
  // Packs ranges packed_ … end-1 into the stream.
  void pack(uint16_t end);
  // Packs a lent scan's ranges up to stream byte stream_end; false if the
  // lender has overwritten them.
  bool ranges_ready(uint16_t stream_end);

  CanTx* tx_;
  Config config_{};
  // The scan being sent (or waiting): its header and its packed bit stream.
  uint8_t id_ = 0;
  uint8_t cluster_ = 1;
  uint16_t first_step_ = 0;
  uint16_t last_step_ = 0;
  uint16_t count_ = 0;
  uint32_t start_time_us_ = 0;
  uint32_t crc_ = 0;         // CRC-32 state over the data frames queued so far
  uint16_t frames_ = 0;      // data frames of this scan
  uint16_t next_frame_ = 0;  // next data frame to queue
  uint32_t last_progress_tick_ = 0;
  bool pending_ = false;
  uint8_t next_id_ = 0;
  uint32_t sent_ = 0;
  uint32_t aborted_ = 0;
  uint32_t refused_busy_ = 0;
  uint32_t refused_invalid_ = 0;
  uint32_t overwritten_count_ = 0;
  // The ranges still to pack (a lent scan), how many are packed.
  const uint16_t* ranges_ = nullptr;
  uint16_t packed_ = 0;
  Lease lease_{};
  bool overwritten_ = false;
  uint8_t stream_[(kMaxRanges * kCodeBits + 7) / 8] = {};
};

inline constexpr rt::Rule<ScanSender, ScanSenderState> ScanSender::kTable[3] = {
    {State::Idle, State::Sending, "start", &ScanSender::can_start, &ScanSender::send_begin},
    {State::Sending, State::Idle, "finish", &ScanSender::all_data_queued, &ScanSender::send_end},
    {State::Sending, State::Idle, "abort", &ScanSender::gave_up, &ScanSender::abandon},
};

}  // namespace ugv::can
