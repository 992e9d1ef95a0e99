#include "nodes/demo/demo_node.hpp"

#include "machines/demo/averager.hpp"
#include "machines/demo/heartbeat.hpp"
#include "machines/demo/line_parser.hpp"
#include "machines/demo/sampler.hpp"
#include "runtime/node.hpp"
#include "runtime/ring.hpp"

namespace ugv::nodes::demo {
namespace {

using ugv::demo::Averager;
using ugv::demo::Heartbeat;
using ugv::demo::LineParser;
using ugv::demo::Sampler;

// The node object: its machines and what only it knows (the UART's ring, the
// script's clock). Rebuilt by start().
class Demo {
 public:
  template <size_t N>
  Demo(const rt::SlotDecl (&slots)[N], uint32_t first_tick) : scheduler(slots), first_tick(first_tick) {}

  LineParser line_parser{"line_parser"};
  Sampler sampler{"sampler"};
  Averager averager{"averager"};
  Heartbeat heartbeat{"heartbeat"};
  // The UART receive ring: filled from the "interrupt", drained by line_parser.
  rt::Ring<uint8_t, 64> uart_rx;
  rt::Scheduler<4> scheduler;
  uint32_t first_tick;
  uint32_t uart_dropped = 0;
};

rt::Resident<Demo> node;

//                      slot       period  phase  budget_us  machines
constexpr rt::SlotDecl kSlots[] = {
    {"uart_rx",        1,      0,      50,  {&node->line_parser}},
    {"sample",         1,      0,      20,  {&node->sampler}},
    {"average",       10,      3,      50,  {&node->averager}},
    {"heartbeat",    100,      7,      20,  {&node->heartbeat}},
};
//   writer port                                        reader port
constexpr rt::ChannelDecl kChannels[] = {
    rt::wire(node->line_parser, &LineParser::setpoint_out, node->sampler, &Sampler::setpoint),  // 1 -> 1
    rt::wire(node->sampler, &Sampler::value_out, node->averager, &Averager::samples),           // 1 -> 10, hold
    rt::wire(node->heartbeat, &Heartbeat::led, node->sampler, &Sampler::heartbeat),             // 100 -> 1, unit delay
};
static_assert(rt::valid_node(kSlots, kChannels));

// The command script a host would send: each line arrives in one burst at its
// tick, faster than the parser's budget of 8 bytes per release drains it.
struct ScriptLine {
  uint32_t tick;
  const char* text;
};
constexpr ScriptLine kScript[] = {
    {2, "$SET,100\n"},
    {300, "$SET,20\n"},
    {480, "$SET,THIS-LINE-IS-TOO-LONG\n"},
    {560, "$SET,abc\n"},
    {600, "$SE$SET,90\n"},
    {800, "$SET,30\n"},
};

void interrupt_side(Demo& n, uint32_t tick) {
  for (const ScriptLine& line : kScript) {
    if (tick - n.first_tick != line.tick) continue;
    for (const char* p = line.text; *p != '\0'; ++p) {
      if (!n.uart_rx.push(static_cast<uint8_t>(*p))) ++n.uart_dropped;
    }
  }
}

}  // namespace

void start(uint32_t first_tick) {
  Demo& n = node.start(kSlots, first_tick);
  rt::bind_channels(kSlots, kChannels);
  n.line_parser.set_inbox(&n.uart_rx, 8);
  n.scheduler.start(first_tick);
}

void run_tick(uint32_t tick, uint32_t now_tick) {
  interrupt_side(*node, tick);
  node->scheduler.run_tick(tick, now_tick);
}

rt::SchedulerCore& scheduler() { return node->scheduler; }

void format_outcome(rt::Text& out) {
  const Demo& n = *node;
  out.put("set point ").snum(n.line_parser.setpoint()).put(", lines accepted ").num(n.line_parser.lines())
      .put(", rejected ").num(n.line_parser.rejected()).put(", sample ").snum(n.sampler.value())
      .put(", mean ").snum(n.averager.mean()).put(", heartbeats ").num(n.heartbeat.beats())
      .put(", uart bytes dropped ").num(n.uart_dropped).put(", parser budget hits ")
      .num(n.line_parser.budget_exhausted()).put('\n');
}

}  // namespace ugv::nodes::demo
