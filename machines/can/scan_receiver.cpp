#include "machines/can/scan_receiver.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::can {

bool ScanReceiver::attach(CanRx& rx) {
  return rx.add_handler(id::scan_begin, CanRx::kExactId, &ScanReceiver::on_frame, this) &&
         rx.add_handler(id::scan_data, CanRx::kExactId, &ScanReceiver::on_frame, this) &&
         rx.add_handler(id::scan_end, CanRx::kExactId, &ScanReceiver::on_frame, this);
}

uint32_t ScanReceiver::scans_dropped() const {
  uint32_t n = 0;
  for (uint32_t d : drops_) n += d;
  return n;
}

bool ScanReceiver::begin_valid(const CanFrame& f) const {
  ScanBegin b;
  if (!decode(f, b).frame_ok()) return false;
  return well_formed(b.first_step, b.last_step, b.cluster, range_count(b.first_step, b.last_step, b.cluster));
}

void ScanReceiver::open_scan(const CanFrame& f) {
  ScanBegin b;
  decode(f, b);  // begin_valid() took it
  scan_.scan_id = static_cast<uint8_t>(b.scan_id);
  scan_.start_time_us = b.start_time_us;
  scan_.first_step = b.first_step;
  scan_.last_step = b.last_step;
  scan_.cluster = b.cluster;
  scan_.count = range_count(scan_.first_step, scan_.last_step, scan_.cluster);
  scan_.begin_rx_us = f.time_us;
  scan_.end_rx_us = 0;
  frames_expected_ = data_frame_count(scan_.count);
  frames_received_ = 0;
  decoded_ = 0;
  carry_count_ = 0;
  crc_state_ = kCrc32Init;
}

void ScanReceiver::drop_scan(ScanDrop reason) { ++drops_[static_cast<uint8_t>(reason)]; }

void ScanReceiver::on_item(const CanFrame& frame) {
  const bool open = state() == State::Receiving;
  if (open) last_frame_tick_ = current_release().tick;
  switch (frame.id) {
    case id::scan_begin:
      if (open) drop_scan(ScanDrop::begin_while_open);
      if (!begin_valid(frame)) {
        ++bad_begins_;
        if (open) go(E::drop);
        return;
      }
      open_scan(frame);
      last_frame_tick_ = current_release().tick;
      go(open ? E::restart : E::open);
      return;
    case id::scan_data:
      if (!open) {
        ++orphans_;
        return;
      }
      data(frame);
      return;
    case id::scan_end:
      if (!open) {
        ++orphans_;
        return;
      }
      end(frame);
      return;
    default:
      return;  // not a scan frame: not ours
  }
}

void ScanReceiver::data(const CanFrame& f) {
  const uint16_t index = frames_received_;
  if (index >= frames_expected_) {
    drop_scan(ScanDrop::wrong_count);
    go(E::drop);
    return;
  }
  if (f.dlc < 1 || f.dlc != data_frame_dlc(scan_.count, index)) {
    drop_scan(ScanDrop::malformed);
    go(E::drop);
    return;
  }
  if ((f.data[0] & 0x0Fu) != (scan_.scan_id & 0x0Fu)) {
    drop_scan(ScanDrop::other_scan);
    go(E::drop);
    return;
  }
  if ((f.data[0] >> 4) != (index & 0x0Fu)) {
    drop_scan(ScanDrop::missing_index);
    go(E::drop);
    return;
  }
  ++frames_received_;
  // Two codes in every three stream bytes (code 2j = b0 | (b1 & 0xF) << 8,
  // code 2j + 1 = b1 >> 4 | b2 << 4): the bytes of a triplet that the frame
  // does not complete wait in carry_ for the next one.
  uint8_t bytes[2 + kStreamBytesPerFrame];
  uint8_t n = carry_count_;
  bytes[0] = carry_[0];
  bytes[1] = carry_[1];
  uint32_t crc = crc_state_;
  for (uint8_t i = 1; i < f.dlc; ++i) {
    const uint8_t b = f.data[i];
    crc = crc32_update(crc, b);
    bytes[n++] = b;
  }
  crc_state_ = crc;
  uint16_t* const out = scan_.range_mm;
  uint16_t k = decoded_;
  const uint16_t count = scan_.count;
  uint8_t at = 0;
  for (; at + 3 <= n && k + 2 <= count; at = static_cast<uint8_t>(at + 3)) {
    const uint8_t b0 = bytes[at], b1 = bytes[at + 1], b2 = bytes[at + 2];
    out[k++] = decode_range(static_cast<uint16_t>(b0 | (b1 & 0x0Fu) << 8));
    out[k++] = decode_range(static_cast<uint16_t>(b1 >> 4 | b2 << 4));
  }
  // An odd count ends in two bytes: its last code and four pad bits.
  if (n - at == 2 && k + 1 == count) {
    out[k++] = decode_range(static_cast<uint16_t>(bytes[at] | (bytes[at + 1] & 0x0Fu) << 8));
    at = static_cast<uint8_t>(at + 2);
  }
  decoded_ = k;
  // At most two bytes are left of a well-formed stream (the DLCs were checked).
  carry_count_ = static_cast<uint8_t>(n - at < 2 ? n - at : 2);
  for (uint8_t i = 0; i < carry_count_; ++i) carry_[i] = bytes[at + i];
}

void ScanReceiver::end(const CanFrame& f) {
  ScanEnd e;
  if (!decode(f, e).frame_ok()) {
    drop_scan(ScanDrop::malformed);
    go(E::drop);
    return;
  }
  if (e.scan_id != scan_.scan_id) {
    drop_scan(ScanDrop::other_scan);
    go(E::drop);
    return;
  }
  if (e.count != scan_.count) {
    drop_scan(ScanDrop::wrong_count);
    go(E::drop);
    return;
  }
  if (frames_received_ != frames_expected_) {
    drop_scan(ScanDrop::missing_index);
    go(E::drop);
    return;
  }
  if (e.crc32 != crc32_final(crc_state_)) {
    drop_scan(ScanDrop::bad_crc);
    go(E::drop);
    return;
  }
  scan_.end_rx_us = f.time_us;
  ++delivered_;
  go(E::complete);
  if (sink_ != nullptr) sink_(sink_context_, scan_);
}

void ScanReceiver::on_release() {
  if (state() == State::Receiving && current_release().tick - last_frame_tick_ >= timeout_ticks_) {
    drop_scan(ScanDrop::timeout);
    go(E::timeout);
  }
}

}  // namespace ugv::can

UGV_REGISTER_MACHINE(ugv::can::ScanReceiver);
