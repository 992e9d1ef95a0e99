#include "machines/scip/scip_driver.hpp"

namespace ugv::scip {

void ScipDriver::connect(ScipParserCore& parser, const ByteSink& sink, const BitrateSink& bitrate) {
  parser_ = &parser;
  sink_ = sink;
  bitrate_ = bitrate;
  Listener listener;
  listener.context = this;
  listener.scan = &ScipDriver::on_scan;
  listener.reply = &ScipDriver::on_reply;
  listener.error = &ScipDriver::on_error;
  parser.connect(listener);
  bytes_seen_ = parser.bytes();
}

void ScipDriver::on_scan(void* context, const Scan& scan) {
  auto* self = static_cast<ScipDriver*>(context);
  ++self->scan_seq_;
  ++self->scans_;
  ++self->scans_since_request_;
  self->last_remaining_ = scan.echo.scans;
  self->consecutive_bad_ = 0;
  self->hunt_ = 0;  // a valid reply: the line's rate is right
  if (self->consumer_.scan != nullptr) self->consumer_.scan(self->consumer_.context, scan);
}

void ScipDriver::on_reply(void* context, const Reply& reply) {
  auto* self = static_cast<ScipDriver*>(context);
  ++self->response_seq_;
  self->response_cmd_ = reply.echo.command;
  self->response_protocol_ = reply.protocol;
  self->response_status_ = reply.status;
  self->response_ok_ = true;
  self->consecutive_bad_ = 0;
  self->hunt_ = 0;
  if (reply.protocol == Protocol::Scip11) self->found_scip11_ = true;
}

void ScipDriver::on_error(void* context, const Error& error) {
  auto* self = static_cast<ScipDriver*>(context);
  if (error.kind != ErrorKind::Status) {
    ++self->faults_.bad_replies;
    if (self->consecutive_bad_ < 0xFF) ++self->consecutive_bad_;
    return;
  }
  ++self->response_seq_;
  self->response_cmd_ = error.command;
  self->response_protocol_ = error.protocol;
  self->response_status_ = error.status;
  self->response_ok_ = false;
  self->hunt_ = 0;  // refused, but in a reply the line carried intact
  if (error.protocol == Protocol::Scip11) self->found_scip11_ = true;
  // A SCIP 1.1 sensor does not know the probe's QT; its refusal is the answer
  // the probe looks for, not a fault.
  if (self->state() == State::Probe && error.protocol == Protocol::Scip11) return;
  ++self->faults_.status_errors;
  if (self->consecutive_bad_ < 0xFF) ++self->consecutive_bad_;
}

void ScipDriver::on_release() {
  if (parser_ != nullptr && parser_->bytes() != bytes_seen_) {
    bytes_seen_ = parser_->bytes();
    last_byte_tick_ = now();
  }
}

bool ScipDriver::stalled() {
  // Silence counts from the later of the last byte and the last command.
  const uint32_t since_byte = now() - last_byte_tick_;
  const uint32_t since_sent = now() - sent_tick_;
  const uint32_t silent = since_byte < since_sent ? since_byte : since_sent;
  return silent >= config_.stall_ticks;
}

bool ScipDriver::md_done() {
  if (config_.request.scans == 0 || scan_seq_ == handled_scan_seq_) return false;
  // The data replies count the scans still to come in their echo; counting
  // them here as well covers firmware that counts from N down to 1.
  return last_remaining_ == 0 || scans_since_request_ >= config_.request.scans;
}

void ScipDriver::write_line(const uint8_t* bytes, size_t n) {
  if (n == 0 || sink_.write == nullptr || !sink_.write(sink_.context, bytes, n)) ++faults_.write_refused;
}

void ScipDriver::send(Command c, bool fresh_line) {
  uint8_t line[1 + kMaxCommandLine];
  const size_t lead = fresh_line ? 1 : 0;
  line[0] = '\n';
  uint8_t* const text = line + lead;
  const size_t cap = kMaxCommandLine;
  size_t n = 0;
  if (c == config_.request.command) {
    n = format_request(config_.request, text, cap);
  } else if (c == Command::SS) {
    n = format_bitrate(config_.bitrate, text, cap);
  } else {
    n = format_command(c, text, cap);
  }
  write_line(line, n == 0 ? 0 : n + lead);
  awaited_ = c;
  sent_tick_ = now();
  handled_seq_ = response_seq_;  // only an answer that comes after this counts
  handled_scan_seq_ = scan_seq_;
  scans_since_request_ = 0;
}

void ScipDriver::set_line_bitrate(uint32_t bitrate) {
  line_bitrate_ = bitrate;
  if (bitrate_.set != nullptr) bitrate_.set(bitrate_.context, bitrate);
  if (parser_ != nullptr) parser_->restart_line();
}

uint32_t ScipDriver::hunt_rate(uint8_t i) const {
  const uint32_t power_on = config_.power_on_bitrate;
  const bool target = switching();
  if (i == 0) return power_on;
  if (target && i == 1) return config_.bitrate;
  uint8_t k = static_cast<uint8_t>(i - (target ? 2 : 1));
  for (uint32_t r : kBitrates) {
    if (r == power_on || (target && r == config_.bitrate)) continue;
    if (k == 0) return r;
    --k;
  }
  return 0;
}

void ScipDriver::open_line() {
  // The driver owns the UART's rate from the first release: the board may
  // have opened it at any.
  set_line_bitrate(config_.power_on_bitrate);
}

void ScipDriver::send_probe() {
  consecutive_bad_ = 0;
  send(Command::QT, true);
}

void ScipDriver::count_silent_probe() {
  ++faults_.silent_probes;
  consecutive_bad_ = 0;
}

void ScipDriver::send_request() { send(config_.request.command); }

void ScipDriver::send_reset() {
  if (garbled()) {
    ++faults_.garbled;
  } else if (stalled()) {
    ++faults_.stalls;
  } else {
    ++faults_.unanswered;
  }
  ++faults_.resets;
  consecutive_bad_ = 0;
  send(Command::RS);
}

void ScipDriver::change_bitrate() {
  set_line_bitrate(config_.bitrate);
  settle_from_tick_ = now();
}

void ScipDriver::after_reset() {
  // RS has put the sensor back at its power-on rate once it had answered.
  if (line_bitrate_ != config_.power_on_bitrate) set_line_bitrate(config_.power_on_bitrate);
}

void ScipDriver::after_silent_reset() {
  ++faults_.reset_unanswered;
  // The next rate of the order that differs from the present one (the order
  // holds at least two distinct rates, so two passes find one).
  for (uint8_t tries = 0; tries < 2 * (kBitrateCount + 2); ++tries) {
    const uint32_t rate = hunt_rate(hunt_);
    if (rate == 0) {
      hunt_ = 0;
      continue;
    }
    ++hunt_;
    if (rate != line_bitrate_) {
      ++faults_.bitrate_hunts;
      set_line_bitrate(rate);
      break;
    }
  }
}

}  // namespace ugv::scip

UGV_REGISTER_MACHINE(ugv::scip::ScipDriver);
