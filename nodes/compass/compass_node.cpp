#include "nodes/compass/compass_node.hpp"

#include <new>

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"
#include "machines/nmea/nmea_parser.hpp"

namespace ugv::nodes::compass {
namespace {

// The CanTx is built before start() knows the board's port, so it sends through
// this forwarder to whatever port start() was given.
can::CanPort g_port{};
bool forward(void*, const can::CanFrame& frame) {
  return g_port.try_send != nullptr && g_port.try_send(g_port.context, frame);
}

Storage<rt::Ring<uint8_t, kUartRing>> g_uart;  // constructed by start()
rt::Ring<uint8_t, kUartRing>& g_uart_rx = g_uart.object;
can::CanFrame g_queue[kCanQueue];
nmea::NmeaParser parser{nmea::Config{}, "compass_nmea"};
can::CanTx can_tx{g_queue, can::CanPort{nullptr, &forward}, "compass_can_tx"};
NodeBeat beat{&can_tx, can::id::compass_heartbeat, can::id::compass_status, "compass_beat"};

// Budgets: the worst release measured on the target (Cortex-M3 at 25 MHz, one
// instruction a cycle: `ugv pil thesis-obstacle-1`, the whole mission) plus
// 50 %, rounded up to 10 µs: uart 1 200 instructions (48 µs), can_tx 300
// (12 µs), heartbeat 525 (21 µs, with the status frame).
//                      slot     period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[] = {
    {"uart",          1,      0,      80,  {&parser}},
    {"can_tx",        1,      0,      20,  {&can_tx}},
    {"heartbeat",   100,      5,      40,  {&beat}},
};
static_assert(rt::valid_schedule(kSlots));

rt::Scheduler<3> g_scheduler{kSlots};

Config g_config{};
uint32_t g_headings = 0;
uint32_t g_refused = 0;

// The parser's sink, called while it evaluates the LF of a sentence: packs the
// heading at once (nothing else is kept of the sentence).
void on_sentence(void*, const nmea::Event& event) {
  if (event.outcome != nmea::Outcome::Accepted) return;
  const nmea::Sentence& s = *event.sentence;
  double heading = 0.0;
  uint8_t source = 0;
  if (s.type == nmea::SentenceType::Hdt) {
    if (!s.hdt.has_heading) {
      ++g_refused;
      return;
    }
    heading = s.hdt.heading_deg;
  } else if (s.type == nmea::SentenceType::Hdg) {
    if (!s.hdg.true_heading_deg(g_config.variation_deg, heading)) {
      ++g_refused;
      return;
    }
    source = s.hdg.has_variation ? 1 : 2;
  } else {
    return;  // a GPS sentence on the compass line: not ours to send
  }
  // 359.996° rounds to 360.00°, which the map's cyclic heading sends as 0.00°.
  can::CanFrame f;
  f.id = can::id::compass_heading;
  f.time_us = s.rx_tick * kTickUs;
  can::encode(can::CompassHeading{.heading_deg = heading, .sample_time_us = f.time_us, .source = source}, f);
  can_tx.send(f);
  ++g_headings;
}

NodeCounters node_counters(void*) {
  NodeCounters c;
  c.input_errors = parser.rejected();
  c.can_tx_dropped = can_tx.frames_dropped();
  c.slot_overruns = g_scheduler.total_overruns();
  return c;
}

uint8_t node_mode(void*) {
  // Degraded while the bus takes no frames: everything the node measures is stale.
  return can_tx.state() == can::TxState::Stalled ? 2 : 1;
}

}  // namespace

void start(uint32_t first_tick, can::CanPort port, const Config& config) {
  g_port = port;
  g_config = config;
  g_headings = 0;
  g_refused = 0;
  // Rebuilt in place (static storage, no heap) so that a restart begins clean.
  new (&g_uart_rx) rt::Ring<uint8_t, kUartRing>();
  nmea::Config nc;
  nc.allow_no_checksum = config.allow_no_checksum;
  new (&parser) nmea::NmeaParser(nc, "compass_nmea");
  new (&can_tx) can::CanTx(g_queue, can::CanPort{nullptr, &forward}, "compass_can_tx");
  new (&beat) NodeBeat(&can_tx, can::id::compass_heartbeat, can::id::compass_status, "compass_beat");
  parser.set_inbox(&g_uart_rx, kUartBudget);
  parser.connect(&on_sentence, nullptr);
  beat.configure(first_tick, 10, NodeBeat::Hooks{nullptr, &node_counters, &node_mode});
  g_scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) { g_scheduler.run_tick(tick, now_tick); }

rt::Ring<uint8_t, kUartRing>& uart_rx() { return g_uart_rx; }

rt::SchedulerCore& scheduler() { return g_scheduler; }

Counters counters() {
  Counters c;
  c.headings_sent = g_headings;
  c.headings_refused = g_refused;
  c.nmea_accepted = parser.accepted();
  c.nmea_rejected = parser.rejected();
  c.nmea_skipped = parser.skipped();
  c.uart_overflows = g_uart_rx.overflows();
  c.can_sent = can_tx.frames_sent();
  c.can_dropped = can_tx.frames_dropped();
  c.slot_overruns = g_scheduler.total_overruns();
  c.heartbeats = beat.beats();
  return c;
}

void format_status(rt::Text& out) {
  const Counters c = counters();
  out.put("compass node: headings ").num(c.headings_sent).put(", refused ").num(c.headings_refused)
      .put(", nmea accepted ").num(c.nmea_accepted).put(", rejected ").num(c.nmea_rejected)
      .put(", skipped ").num(c.nmea_skipped).put(", uart overflows ").num(c.uart_overflows)
      .put(", can sent ").num(c.can_sent).put(", dropped ").num(c.can_dropped)
      .put(", slot overruns ").num(c.slot_overruns).put(", heartbeats ").num(c.heartbeats).put('\n');
}

}  // namespace ugv::nodes::compass
