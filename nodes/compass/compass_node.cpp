#include "nodes/compass/compass_node.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"
#include "machines/nmea/nmea_parser.hpp"
#include "runtime/node.hpp"
#include "msg/units.hpp"

namespace ugv::nodes::compass {
namespace {

// The node object: its machines, the UART ring the board's interrupt fills and
// the transmit queue. Rebuilt by start().
class Compass {
 public:
  Compass(const rt::SlotDecl (&slots)[3], uint32_t first_tick, can::CanPort port, const Config& config);

  rt::Ring<uint8_t, kUartRing> uart_rx;
  nmea::NmeaParser parser;
  can::CanFrame queue[kCanQueue];
  can::CanTx can_tx;
  NodeBeat beat{&can_tx, can::id::compass_heartbeat, can::id::compass_status, "compass_beat"};
  rt::Scheduler<3> scheduler;
  Config config;
  uint32_t headings = 0;
  uint32_t refused = 0;

  // The parser's sink, called while it evaluates the LF of a sentence: packs the
  // heading at once (nothing else is kept of the sentence).
  static void on_sentence(void* self, const nmea::Event& event);
  static NodeCounters node_counters(void* self);
  static uint8_t node_mode(void* self);
};

rt::Resident<Compass> node;

// Budgets: the worst release measured on the target (Cortex-M3 at 25 MHz, one
// instruction a cycle: `ugv pil thesis-obstacle-1`, the whole mission) plus
// 50 %, rounded up to 10 µs (docs/performance.md).
//                      slot     period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[] = {
    {"uart",          1,      0,      80,  {&node->parser}},
    {"can_tx",        1,      0,      20,  {&node->can_tx}},
    {"heartbeat",   100,      5,      40,  {&node->beat}},
};
static_assert(rt::valid_node(kSlots));

nmea::Config parser_config(const Config& config) {
  nmea::Config nc;
  nc.allow_no_checksum = config.allow_no_checksum;
  return nc;
}

Compass::Compass(const rt::SlotDecl (&slots)[3], uint32_t first_tick, can::CanPort port, const Config& config)
    : parser(parser_config(config), "compass_nmea"),
      can_tx(queue, port, "compass_can_tx"),
      scheduler(slots),
      config(config) {
  parser.set_inbox(&uart_rx, kUartBudget);
  parser.connect(&Compass::on_sentence, this);
  beat.configure(first_tick, 10, NodeBeat::Hooks{this, &Compass::node_counters, &Compass::node_mode});
}

void Compass::on_sentence(void* self, const nmea::Event& event) {
  Compass& n = *static_cast<Compass*>(self);
  if (event.outcome != nmea::Outcome::Accepted) return;
  const nmea::Sentence& s = *event.sentence;
  double heading = 0.0;
  uint8_t source = 0;
  if (s.type == nmea::SentenceType::Hdt) {
    if (!s.hdt.has_heading) {
      ++n.refused;
      return;
    }
    heading = s.hdt.heading_deg;
  } else if (s.type == nmea::SentenceType::Hdg) {
    if (!s.hdg.true_heading_deg(n.config.variation_deg, heading)) {
      ++n.refused;
      return;
    }
    source = s.hdg.has_variation ? 1 : 2;
  } else {
    return;  // a GPS sentence on the compass line: not ours to send
  }
  // 359.996° rounds to 360.00°, which the map's cyclic heading sends as 0.00°.
  can::CanFrame f;
  f.id = can::id::compass_heading;
  f.time_us = s.rx_tick * msg::kTickUs;
  can::encode(can::CompassHeading{.heading_deg = heading, .sample_time_us = f.time_us, .source = source}, f);
  n.can_tx.send(f);
  ++n.headings;
}

NodeCounters Compass::node_counters(void* self) {
  const Compass& n = *static_cast<const Compass*>(self);
  NodeCounters c;
  c.input_errors = n.parser.rejected();
  c.can_tx_dropped = n.can_tx.frames_dropped();
  c.slot_overruns = n.scheduler.total_overruns();
  return c;
}

uint8_t Compass::node_mode(void* self) {
  // Degraded while the bus takes no frames: everything the node measures is stale.
  return static_cast<const Compass*>(self)->can_tx.state() == can::TxState::Stalled ? 2 : 1;
}

}  // namespace

void start(uint32_t first_tick, can::CanPort port, const Config& config) {
  node.start(kSlots, first_tick, port, config).scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) { node->scheduler.run_tick(tick, now_tick); }

rt::Ring<uint8_t, kUartRing>& uart_rx() { return node->uart_rx; }

rt::SchedulerCore& scheduler() { return node->scheduler; }
uint8_t slot_count() { return static_cast<uint8_t>(sizeof kSlots / sizeof kSlots[0]); }

Counters counters() {
  const Compass& n = *node;
  Counters c;
  c.headings_sent = n.headings;
  c.headings_refused = n.refused;
  c.nmea_accepted = n.parser.accepted();
  c.nmea_rejected = n.parser.rejected();
  c.nmea_skipped = n.parser.skipped();
  c.uart_overflows = n.uart_rx.overflows();
  c.can_sent = n.can_tx.frames_sent();
  c.can_dropped = n.can_tx.frames_dropped();
  c.slot_overruns = n.scheduler.total_overruns();
  c.heartbeats = n.beat.beats();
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
