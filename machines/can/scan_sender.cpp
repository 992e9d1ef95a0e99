#include "machines/can/scan_sender.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"
#include "runtime/clock.hpp"

namespace ugv::can {
// Two codes fill three stream bytes (code i in bits 12i … 12i+11): each pair
// is put together with constant shifts, no read-modify-write of the stream.
void ScanSender::pack(uint16_t end) {
  const uint16_t* r = ranges_ + packed_;
  uint8_t* out = stream_ + packed_ / 2 * 3;
  for (uint16_t n = static_cast<uint16_t>((end - packed_) / 2); n != 0; --n, r += 2, out += 3) {
    const uint32_t a = encode_range(r[0]);
    const uint32_t b = encode_range(r[1]);
    out[0] = static_cast<uint8_t>(a);
    out[1] = static_cast<uint8_t>((a >> 8) | (b << 4));
    out[2] = static_cast<uint8_t>(b >> 4);
  }
  packed_ = static_cast<uint16_t>(end & ~1u);
  if (packed_ != end) {  // the odd last range
    const uint32_t a = encode_range(r[0]);
    out[0] = static_cast<uint8_t>(a);
    out[1] = static_cast<uint8_t>(a >> 8);  // the pad bits are 0
    packed_ = end;
  }
}

bool ScanSender::take(const LaserScan& scan) {
  if (busy()) {
    ++refused_busy_;
    return false;
  }
  if (!well_formed(scan.first_step, scan.last_step, scan.cluster, scan.count)) {
    ++refused_invalid_;
    return false;
  }
  cluster_ = scan.cluster;
  first_step_ = scan.first_step;
  last_step_ = scan.last_step;
  count_ = scan.count;
  start_time_us_ = scan.start_time_us;
  ranges_ = scan.range_mm;
  packed_ = 0;
  overwritten_ = false;
  // The CRC is taken frame by frame as the data frames are queued (the same
  // bytes in the same order), so that no single release pays for all of it.
  crc_ = kCrc32Init;
  frames_ = data_frame_count(count_);
  next_frame_ = 0;
  pending_ = true;
  return true;
}

bool ScanSender::submit(const LaserScan& scan) {
  if (!take(scan)) return false;
  pack(count_);
  ranges_ = nullptr;
  lease_ = Lease{};
  return true;
}

bool ScanSender::lend(const LaserScan& scan, const Lease& lease) {
  if (lease.intact == nullptr || !take(scan)) return false;
  lease_ = lease;
  return true;
}

void ScanSender::pack_now() {
  if (ranges_ == nullptr) return;
  if (packed_ < count_) pack(count_);
  ranges_ = nullptr;
}

bool ScanSender::ranges_ready(uint16_t stream_end) {
  if (ranges_ == nullptr || packed_ == count_) return true;
  // The ranges that fill the stream up to stream_end (12 bits each, rounded up).
  uint32_t need = (uint32_t{stream_end} * 8 + kCodeBits - 1) / kCodeBits;
  if (need > count_) need = count_;
  if (need <= packed_) return true;
  if (!lease_.intact(lease_.context)) {
    overwritten_ = true;  // the abort rule takes it from here
    return false;
  }
  // Pairs at a time: the stream bytes of a pair are complete only with both.
  if ((need & 1u) != 0 && need < count_) ++need;
  pack(static_cast<uint16_t>(need));
  if (packed_ == count_) ranges_ = nullptr;  // the lender's array is free again
  return true;
}

bool ScanSender::room() const { return tx_ != nullptr && tx_->free_slots() > config_.reserve; }

bool ScanSender::queue(const CanFrame& frame) {
  const SendResult r = tx_->send(frame);
  return r == SendResult::queued || r == SendResult::queued_displacing;
}

bool ScanSender::can_start() {
  return pending_ && room() && tx_->queued_between(id::scan_begin, id::scan_end) == 0;
}

void ScanSender::send_begin() {
  id_ = next_id_++;
  pending_ = false;
  // submit() took only well-formed scans: every field is inside its signal's range.
  CanFrame f = make_frame(message(id::scan_begin), rt::clock_us());
  encode(ScanBegin{.scan_id = id_,
                   .start_time_us = start_time_us_,
                   .first_step = first_step_,
                   .last_step = last_step_,
                   .cluster = cluster_},
         f);
  queue(f);
  last_progress_tick_ = current_release().tick;
}

void ScanSender::on_release() {
  if (state() != State::Sending || next_frame_ >= frames_) return;
  // Counted once: nothing else queues frames during the loop, and the reserve
  // keeps the queue from displacing any.
  uint16_t in_queue = tx_->queued_between(id::scan_begin, id::scan_end);
  uint16_t free = tx_->free_slots();
  if (free <= config_.reserve || in_queue >= config_.window) return;
  const uint16_t bytes = stream_bytes(count_);
  // A lent scan: its ranges for the frames this release may queue, packed in one go.
  uint16_t can_queue = static_cast<uint16_t>(frames_ - next_frame_);
  if (config_.window - in_queue < can_queue) can_queue = static_cast<uint16_t>(config_.window - in_queue);
  if (free - config_.reserve < can_queue) can_queue = static_cast<uint16_t>(free - config_.reserve);
  const uint32_t stream_end = (uint32_t{next_frame_} + can_queue) * kStreamBytesPerFrame;
  if (!ranges_ready(static_cast<uint16_t>(stream_end < bytes ? stream_end : bytes))) return;
  // One time stamp for the frames queued together.
  const uint32_t now_us = rt::clock_us();
  bool progressed = false;
  // Bounded by the window.
  while (next_frame_ < frames_ && free > config_.reserve && in_queue < config_.window) {
    const uint16_t offset = static_cast<uint16_t>(next_frame_ * kStreamBytesPerFrame);
    const uint16_t left = static_cast<uint16_t>(bytes - offset);
    const uint8_t payload = static_cast<uint8_t>(left < kStreamBytesPerFrame ? left : kStreamBytesPerFrame);
    CanFrame f;
    f.id = id::scan_data;
    f.dlc = static_cast<uint8_t>(1 + payload);
    f.time_us = now_us;
    f.data[0] = data_header(id_, next_frame_);
    const uint8_t* src = stream_ + offset;  // packed (ranges_ready)
    uint32_t crc = crc_;
    uint8_t* dst = f.data + 1;
    for (const uint8_t* end = src + payload; src != end; ++src, ++dst) {
      const uint8_t b = *src;
      *dst = b;
      crc = crc32_update(crc, b);
    }
    if (!queue(f)) break;
    crc_ = crc;
    ++next_frame_;
    ++in_queue;
    --free;
    progressed = true;
  }
  if (progressed) last_progress_tick_ = current_release().tick;
}

bool ScanSender::all_data_queued() { return next_frame_ == frames_ && room(); }

void ScanSender::send_end() {
  CanFrame f = make_frame(message(id::scan_end), rt::clock_us());
  encode(ScanEnd{.scan_id = id_, .count = count_, .crc32 = crc32_final(crc_)}, f);
  queue(f);
  ++sent_;
}

bool ScanSender::gave_up() {
  return overwritten_ || current_release().tick - last_progress_tick_ >= config_.stall_ticks;
}

void ScanSender::abandon() {
  // What is still queued of this scan would only make the receiver drop it later
  // (it never gets the scan's end frame).
  tx_->discard_between(id::scan_begin, id::scan_end);
  ++aborted_;
  if (overwritten_) ++overwritten_count_;
  overwritten_ = false;
  ranges_ = nullptr;
}

}  // namespace ugv::can

UGV_REGISTER_MACHINE(ugv::can::ScanSender);
