#include "nodes/gps_lrf/gps_lrf_node.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/scan_codec.hpp"
#include "machines/can/scan_sender.hpp"
#include "machines/nmea/nmea_parser.hpp"
#include "machines/scip/scip_parser.hpp"
#include "runtime/node.hpp"
#include "msg/units.hpp"

namespace ugv::nodes::gps_lrf {
namespace {

// The node object: its machines, the rings the board's interrupts fill and
// drain, the scan lent to the sender and the transmit queue. Rebuilt by start().
class GpsLrf {
 public:
  GpsLrf(const rt::SlotDecl (&slots)[5], uint32_t first_tick, can::CanPort port, const Config& config);

  rt::Ring<uint8_t, kGpsRing> gps_rx;
  rt::Ring<uint8_t, kLrfRing> lrf_rx;
  rt::Ring<uint8_t, kLrfTxRing> lrf_tx;
  // The scan lent to the sender (which packs it as it sends it). The SCIP
  // parser decodes each scan's ranges straight into it (it has no range array
  // of its own), so on a scan only the header is filled in.
  can::LaserScan scan_buf;
  can::CanFrame queue[kCanQueue];
  nmea::NmeaParser gps{nmea::Config{}, "gps_nmea"};
  scip::ScipParserCore lrf{scan_buf.range_mm, "lrf_scip"};
  scip::ScipDriver driver;
  can::CanTx can_tx;
  can::ScanSender scan_sender{&can_tx, "lrf_scan_sender"};
  NodeBeat beat{&can_tx, can::id::gps_lrf_heartbeat, can::id::gps_lrf_status, "gps_lrf_beat"};
  rt::Scheduler<5> scheduler;
  scip::BitrateSink board_bitrate{};
  uint8_t fix_seq = 0;
  uint32_t fixes = 0;
  uint32_t velocities = 0;
  uint32_t scans_submitted = 0;
  uint32_t scans_refused = 0;
  uint32_t lent_scan = 0;

 private:
  void send_gga(const nmea::Gga& g, uint32_t sample_us);
  void send_rmc(const nmea::Rmc& r, uint32_t sample_us);
  void lend(const scip::Scan& scan);
  static void on_sentence(void* self, const nmea::Event& event);
  static void set_lrf_bitrate(void* self, uint32_t bitrate);
  static bool lent_scan_intact(void* self);
  static void reclaim_ranges(void* self);
  static void on_scan(void* self, const scip::Scan& scan);
  static NodeCounters node_counters(void* self);
  static uint8_t node_mode(void* self);
};

rt::Resident<GpsLrf> node;

// Budgets: the worst release measured on the target (Cortex-M3 at 25 MHz, one
// instruction a cycle: `ugv pil thesis-obstacle-1`, the whole mission) plus
// 50 %, rounded up to 10 µs: gps_uart 3 850 instructions (154 µs), scan_tx
// 1 500 (60 µs), can_tx 500 (20 µs), lrf_uart 3 900 (156 µs), heartbeat 600
// (24 µs, with the status frame). The slots of one tick add up to 640 µs at
// most (600 in the odd ticks, where lrf_uart runs, 40 more in every 100th).
//                      slot     period  phase  budget_us  machines
//                      slot     period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[] = {
    {"gps_uart",      1,      0,     240,  {&node->gps}},
    {"scan_tx",       1,      0,      90,  {&node->scan_sender}},
    {"can_tx",        1,      0,      30,  {&node->can_tx}},
    {"lrf_uart",      2,      1,     240,  {&node->lrf, &node->driver}},
    {"heartbeat",   100,      5,      40,  {&node->beat}},
};
static_assert(rt::valid_node(kSlots));

// A UART that cannot follow the driver's SS: the driver is configured not to switch.
scip::DriverConfig driver_config(const Config& config) {
  scip::DriverConfig c = config.lrf;
  if (config.lrf_bitrate.set == nullptr) c.bitrate = 0;
  return c;
}

GpsLrf::GpsLrf(const rt::SlotDecl (&slots)[5], uint32_t first_tick, can::CanPort port, const Config& config)
    : driver(driver_config(config), "lrf_driver"),
      can_tx(queue, port, "gps_lrf_can_tx"),
      scheduler(slots),
      board_bitrate(config.lrf_bitrate) {
  // At most three frames leave per tick (three mailboxes) and the sender tops
  // its window up every tick: four queued scan frames keep the mailboxes full,
  // and each frame queued shifts fewer frames in the priority queue.
  can::ScanSender::Config scan_config;
  scan_config.window = kScanWindow;
  scan_sender.configure(scan_config);
  gps.set_inbox(&gps_rx, kGpsBudget);
  gps.connect(&GpsLrf::on_sentence, this);
  lrf.set_ring(&lrf_rx, kLrfBudget);
  lrf.set_reuse_hook(&GpsLrf::reclaim_ranges, this);
  driver.connect(lrf, scip::ring_sink(lrf_tx), scip::BitrateSink{this, &GpsLrf::set_lrf_bitrate});
  driver.set_scan_consumer(scip::ScanConsumer{this, &GpsLrf::on_scan});
  beat.configure(first_tick, 10, NodeBeat::Hooks{this, &GpsLrf::node_counters, &GpsLrf::node_mode});
}

template <uint16_t Id>
can::CanFrame frame(uint32_t time_us) {
  can::CanFrame f;
  f.id = Id;
  f.time_us = time_us;
  return f;
}

inline constexpr double kMpsPerKnot = 1852.0 / 3600.0;

// The map says what becomes of a value outside its signal's range: the
// position, the status's values and the speed saturate, the course is taken
// modulo 360° (360.00° is sent as 0.00°), the fix counter wraps.
void GpsLrf::send_gga(const nmea::Gga& g, uint32_t sample_us) {
  const uint8_t seq = fix_seq;
  fix_seq = static_cast<uint8_t>((fix_seq + 1) & 31u);
  // Position only with a fix: without one the receiver has nothing to pair
  // (the parser checked the degrees' ranges).
  if (g.has_position) {
    can::CanFrame p = frame<can::id::gps_position>(sample_us);
    can::encode(can::GpsPosition{.latitude_deg = g.lat_deg,
                                 .fix_parity = static_cast<uint8_t>(seq & 1u),
                                 .longitude_deg = g.lon_deg},
                p);
    can_tx.send(p);
  }
  can::CanFrame t = frame<can::id::gps_time>(sample_us);
  can::encode(can::GpsTime{.sample_time_us = sample_us,
                           .utc_time_s = g.has_time ? g.utc_ms * 0.001 : 0.0,
                           .fix_seq = seq},
              t);
  can_tx.send(t);
  // Status is sent with or without a fix: quality 0 is what tells the master so
  // (a quality beyond the map's is refused, and so sent as 0 too).
  can::CanFrame s = frame<can::id::gps_status>(sample_us);
  can::encode(can::GpsStatus{.quality = g.quality,
                             .satellites = g.has_satellites ? g.satellites : 0u,
                             .hdop = g.has_hdop ? g.hdop : 0.0,
                             .diff_age_s = g.has_diff_age ? g.diff_age_s : 0.0,
                             .altitude_m = g.has_altitude ? g.altitude_m : 0.0,
                             .fix_seq = seq},
              s);
  can_tx.send(s);
  ++fixes;
}

void GpsLrf::send_rmc(const nmea::Rmc& r, uint32_t sample_us) {
  if (!r.fix() || !r.has_speed) return;  // no valid motion to report
  can::CanFrame v = frame<can::id::gps_velocity>(sample_us);
  // Course is undefined at rest; some receivers leave it empty: sent as 0.
  can::encode(can::GpsVelocity{.speed_mps = r.speed_kn * kMpsPerKnot,
                               .course_deg = r.has_course ? r.course_deg : 0.0,
                               .sample_time_us = sample_us},
              v);
  can_tx.send(v);
  ++velocities;
}

void GpsLrf::on_sentence(void* self, const nmea::Event& event) {
  GpsLrf& n = *static_cast<GpsLrf*>(self);
  if (event.outcome != nmea::Outcome::Accepted) return;
  const nmea::Sentence& s = *event.sentence;
  const uint32_t sample_us = s.rx_tick * msg::kTickUs;
  if (s.type == nmea::SentenceType::Gga) n.send_gga(s.gga, sample_us);
  if (s.type == nmea::SentenceType::Rmc) n.send_rmc(s.rmc, sample_us);
}

// The driver changes the LRF line's rate: what the ring still holds came at the
// old rate (the consumer may drop what it has not taken), then the board's
// UART follows.
void GpsLrf::set_lrf_bitrate(void* self, uint32_t bitrate) {
  GpsLrf& n = *static_cast<GpsLrf*>(self);
  uint8_t byte = 0;
  while (n.lrf_rx.pop(byte)) {
  }
  if (n.board_bitrate.set != nullptr) n.board_bitrate.set(n.board_bitrate.context, bitrate);
}

// The scan lent to the sender is intact until the parser begins the next one;
// the parser says so before it writes a value (reclaim), and the sender then
// packs what it has not packed yet.
bool GpsLrf::lent_scan_intact(void* self) {
  const GpsLrf& n = *static_cast<const GpsLrf*>(self);
  return n.lrf.scans_begun() == n.lent_scan;
}
void GpsLrf::reclaim_ranges(void* self) { static_cast<GpsLrf*>(self)->scan_sender.pack_now(); }

// A complete scan from the parser (via the driver), its ranges already in
// scan_buf: the header completes the CAN scan, which is lent to the sender. It
// packs the ranges as it queues their frames (a few per release, not all 682
// inside the parser's release): at 750000 baud the next reply begins ~71 ms
// after this one's end, while a scan takes ~51 ms on the bus (thesis-obstacle-1,
// scan_begin to scan_end), so reclaim finds nothing left to pack; at 115200
// replies follow each other at once and the rest is packed at the next reply's
// status line.
void GpsLrf::on_scan(void* self, const scip::Scan& scan) {
  static_cast<GpsLrf*>(self)->lend(scan);
}

void GpsLrf::lend(const scip::Scan& scan) {
  const uint8_t cluster = scan.echo.cluster == 0 ? 1 : scan.echo.cluster;  // SCIP: 0 means 1
  const uint16_t count = can::range_count(scan.echo.first_step, scan.echo.last_step, cluster);
  if (cluster > can::kMaxCluster || count != scan.count ||
      !can::well_formed(scan.echo.first_step, scan.echo.last_step, cluster, count)) {
    ++scans_refused;
    return;
  }
  scan_buf.cluster = cluster;
  scan_buf.first_step = scan.echo.first_step;
  scan_buf.last_step = scan.echo.last_step;
  scan_buf.count = count;
  // The URG-04LX sends a scan after the mirror has swept its last step, one step
  // every 100000/1024 µs from step 0: the reply's first byte (taken in at
  // reply_tick) is about (last_step + 1) steps after step 0.
  const uint32_t sweep_us = static_cast<uint32_t>((uint64_t{scan.echo.last_step} + 1) * 100000u / 1024u);
  scan_buf.start_time_us = scan.reply_tick * msg::kTickUs - sweep_us;
  lent_scan = lrf.scans_begun();
  if (scan_sender.lend(scan_buf, can::ScanSender::Lease{this, &GpsLrf::lent_scan_intact})) {
    ++scans_submitted;
  } else {
    ++scans_refused;  // the previous scan is still on the bus: this one is dropped
  }
}

NodeCounters GpsLrf::node_counters(void* self) {
  const GpsLrf& n = *static_cast<const GpsLrf*>(self);
  NodeCounters c;
  c.input_errors = n.gps.rejected() + n.lrf.counters().errors();
  c.can_tx_dropped = n.can_tx.frames_dropped();
  c.slot_overruns = n.scheduler.total_overruns();
  return c;
}

uint8_t GpsLrf::node_mode(void* self) {
  const GpsLrf& n = *static_cast<const GpsLrf*>(self);
  // Degraded while the bus takes no frames, or while the LRF is not delivering.
  if (n.can_tx.state() == can::TxState::Stalled) return 2;
  const scip::DriverState d = n.driver.state();
  const bool lrf_ok = d == scip::DriverState::Streaming || d == scip::DriverState::GdWait ||
                      d == scip::DriverState::Request;
  return lrf_ok ? 1 : 2;
}


}  // namespace

void start(uint32_t first_tick, can::CanPort port, const Config& config) {
  node.start(kSlots, first_tick, port, config).scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) { node->scheduler.run_tick(tick, now_tick); }

rt::Ring<uint8_t, kGpsRing>& gps_rx() { return node->gps_rx; }
rt::Ring<uint8_t, kLrfRing>& lrf_rx() { return node->lrf_rx; }
rt::Ring<uint8_t, kLrfTxRing>& lrf_tx() { return node->lrf_tx; }
rt::SchedulerCore& scheduler() { return node->scheduler; }
uint8_t slot_count() { return static_cast<uint8_t>(sizeof kSlots / sizeof kSlots[0]); }
const scip::ScipDriver& lrf_driver() { return node->driver; }

Counters counters() {
  const GpsLrf& n = *node;
  Counters c;
  c.fixes_sent = n.fixes;
  c.velocities_sent = n.velocities;
  c.nmea_rejected = n.gps.rejected();
  c.scip_errors = n.lrf.counters().errors();
  c.scans_submitted = n.scans_submitted;
  c.scans_refused = n.scans_refused;
  c.scans_sent = n.scan_sender.scans_sent();
  c.gps_overflows = n.gps_rx.overflows();
  c.lrf_overflows = n.lrf_rx.overflows();
  c.can_sent = n.can_tx.frames_sent();
  c.can_dropped = n.can_tx.frames_dropped();
  c.slot_overruns = n.scheduler.total_overruns();
  c.heartbeats = n.beat.beats();
  return c;
}

void format_status(rt::Text& out) {
  const Counters c = counters();
  out.put("gps_lrf node: fixes ").num(c.fixes_sent).put(", velocities ").num(c.velocities_sent)
      .put(", nmea rejected ").num(c.nmea_rejected).put(", scip errors ").num(c.scip_errors)
      .put(", scans submitted ").num(c.scans_submitted).put(", refused ").num(c.scans_refused)
      .put(", sent ").num(c.scans_sent).put(", driver ").put(node->driver.state_name())
      .put(", uart overflows gps ").num(c.gps_overflows).put(" lrf ").num(c.lrf_overflows)
      .put(", can sent ").num(c.can_sent).put(", dropped ").num(c.can_dropped)
      .put(", slot overruns ").num(c.slot_overruns).put(", heartbeats ").num(c.heartbeats).put('\n');
}

}  // namespace ugv::nodes::gps_lrf
