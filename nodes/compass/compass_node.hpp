#pragma once
// The compass node: the compass UART's bytes (a ring the board's receive
// interrupt fills) go through the NMEA parser; every HDT, or HDG corrected to
// true, becomes one compass_heading frame; a heartbeat every 100 ms and the
// status frame every second. One slot table; no heap.
#include <cstdint>

#include "machines/can/can_tx.hpp"
#include "nodes/common/node_beat.hpp"
#include "runtime/ring.hpp"
#include "runtime/scheduler.hpp"
#include "runtime/text.hpp"

namespace ugv::nodes::compass {

// 38400 baud is 3.84 bytes per ms; the parser drains up to kUartBudget per tick,
// so the ring only has to cover a late tick or two.
inline constexpr size_t kUartRing = 128;
inline constexpr uint16_t kUartBudget = 32;
inline constexpr uint16_t kCanQueue = 8;

struct Config {
  // Used when an HDG sentence carries no variation (east positive).
  double variation_deg = 0.0;
  // Some compasses on a short cable send no '*hh'.
  bool allow_no_checksum = false;
};

// Prepares the node to run from logical tick `first_tick`, sending through `port`.
// May be called again: every machine, ring and counter starts afresh.
void start(uint32_t first_tick, can::CanPort port, const Config& config = Config{});

// One base tick: every slot due at `tick` (`now_tick`: the board's current tick).
void run_tick(uint32_t tick, uint32_t now_tick);

// Filled by the board's UART receive interrupt (or a simulation, or a test).
rt::Ring<uint8_t, kUartRing>& uart_rx();

rt::SchedulerCore& scheduler();
// How many slots the node's table has (known before start(): a PIL image tells
// its host at boot).
uint8_t slot_count();

struct Counters {
  uint32_t headings_sent = 0;    // compass_heading frames queued
  uint32_t headings_refused = 0; // HDG without heading, values that do not pack
  uint32_t nmea_accepted = 0;
  uint32_t nmea_rejected = 0;
  uint32_t nmea_skipped = 0;
  uint32_t uart_overflows = 0;
  uint32_t can_sent = 0;
  uint32_t can_dropped = 0;
  uint32_t slot_overruns = 0;
  uint32_t heartbeats = 0;
};
Counters counters();

void format_status(rt::Text& out);

}  // namespace ugv::nodes::compass
