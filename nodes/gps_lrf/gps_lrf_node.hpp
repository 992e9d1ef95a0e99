#pragma once
// The gps_lrf node: two UARTs. GPS bytes go through the NMEA parser; each GGA
// becomes gps_position (with a fix), gps_time and gps_status, each valid RMC
// gps_velocity. The laser range finder (Hokuyo URG-04LX) is brought up and kept
// scanning by the SCIP driver, whose commands go into a transmit ring the board
// drains to the LRF UART; its replies go through the SCIP parser, and every
// complete scan is sent over CAN by the scan sender. Given the board's setter
// for the LRF UART's rate (Config), the driver moves the line to 750000 baud,
// where every revolution's full scan fits. Heartbeat every 100 ms, status
// every second. One slot table; no heap.
#include <cstdint>

#include "machines/can/can_tx.hpp"
#include "machines/scip/scip_driver.hpp"
#include "nodes/common/node_beat.hpp"
#include "runtime/ring.hpp"
#include "runtime/scheduler.hpp"
#include "runtime/text.hpp"

namespace ugv::nodes::gps_lrf {

// GPS at 38400 baud: 3.84 bytes/ms, drained 32 per tick: the ring covers 16 ms.
inline constexpr size_t kGpsRing = 64;
inline constexpr uint16_t kGpsBudget = 32;
// LRF at 750000 baud (what the driver switches the line to): 75 bytes/ms,
// drained every other tick, 256 per release (1.7 times the line, so a late
// release is caught up within two releases); the ring covers 6.8 ms of line,
// a release late by two periods and more (at 115200: 44 ms). Every other tick
// because the parser and the driver cost ~450 instructions a release even
// with nothing to do, and a line's bytes are copied, not evaluated, one by one.
inline constexpr size_t kLrfRing = 512;
inline constexpr uint16_t kLrfBudget = 256;
// Commands are at most 16 bytes and the driver awaits each answer: room for two.
inline constexpr size_t kLrfTxRing = 32;
// Scan frames queued at once (see start()); the queue holds them and always
// has room for the GPS, heartbeat and status frames of a tick besides.
inline constexpr uint8_t kScanWindow = 4;
inline constexpr uint16_t kCanQueue = 12;

struct Config {
  scip::DriverConfig lrf{};
  // The board's setter for the LRF UART's bit rate (receiver and transmitter),
  // which the driver calls at start-up, after SS and RS, and while it hunts
  // for the sensor's rate. None: the UART keeps its rate, and the driver is
  // then configured not to switch.
  scip::BitrateSink lrf_bitrate{};
};

// Prepares the node to run from logical tick `first_tick`, sending through `port`.
// May be called again: every machine, ring and counter starts afresh.
void start(uint32_t first_tick, can::CanPort port, const Config& config = Config{});

// One base tick: every slot due at `tick` (`now_tick`: the board's current tick).
void run_tick(uint32_t tick, uint32_t now_tick);

// Filled by the board's receive interrupts.
rt::Ring<uint8_t, kGpsRing>& gps_rx();
rt::Ring<uint8_t, kLrfRing>& lrf_rx();
// Drained by the board into the LRF UART.
rt::Ring<uint8_t, kLrfTxRing>& lrf_tx();

rt::SchedulerCore& scheduler();
// How many slots the node's table has (known before start(): a PIL image tells
// its host at boot).
uint8_t slot_count();

struct Counters {
  uint32_t fixes_sent = 0;       // GGA turned into frames
  uint32_t velocities_sent = 0;  // RMC turned into gps_velocity
  uint32_t nmea_rejected = 0;
  uint32_t scip_errors = 0;
  uint32_t scans_submitted = 0;
  uint32_t scans_refused = 0;    // sender busy, or a scan CAN cannot carry
  uint32_t scans_sent = 0;
  uint32_t gps_overflows = 0;
  uint32_t lrf_overflows = 0;
  uint32_t can_sent = 0;
  uint32_t can_dropped = 0;
  uint32_t slot_overruns = 0;
  uint32_t heartbeats = 0;
};
Counters counters();
const scip::ScipDriver& lrf_driver();

void format_status(rt::Text& out);

}  // namespace ugv::nodes::gps_lrf
