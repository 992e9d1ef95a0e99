#include "boards/qemu_mps2_an385/pil_board.hpp"

#include "boards/qemu_mps2_an385/board.hpp"
#include "runtime/clock.hpp"
#include "runtime/text.hpp"
#include "runtime/ticklog.hpp"

namespace ugv::boards::mps2::pil_board {
namespace {

constexpr unsigned kLinkUart = 0;
constexpr uint32_t kLinkBaud = 921600;  // QEMU does not pace its UARTs; a board would

// UART0 is polled: its one-byte receive buffer is the flow control (QEMU hands
// it the host's next byte only when the node has taken the last), so nothing is
// lost while the node is busy. Its receive interrupt is enabled only to end WFI;
// PRIMASK stays set, so no handler runs (and none lands inside a slot).
struct UartRegs {
  volatile uint32_t data, state, ctrl, intstatus, bauddiv;
};
UartRegs& link_uart() { return *reinterpret_cast<UartRegs*>(0x40004000u); }
constexpr uint32_t kUartRxFull = 1u << 1, kUartRxIntEn = 1u << 3, kUartRxInt = 1u << 1;
constexpr unsigned kLinkRxIrq = 0;
volatile uint32_t* const kNvicIser = reinterpret_cast<volatile uint32_t*>(0xE000E100u);
volatile uint32_t* const kNvicIcpr = reinterpret_cast<volatile uint32_t*>(0xE000E280u);

struct TimerRegs {
  volatile uint32_t ctrl, value, reload, intstatus;
};
TimerRegs& timer1() { return *reinterpret_cast<TimerRegs*>(0x40001000u); }

// Free-running clock from timer 1 (a down counter).
uint32_t g_last_count = 0;
uint64_t g_counts = 0;
uint32_t g_us = 0;
uint32_t g_fifths = 0;  // of a microsecond, not yet carried into g_us

void read_counter() {
  const uint32_t v = timer1().value;
  const uint32_t d = g_last_count - v;
  g_last_count = v;
  g_counts += d;
  // 1 count = 40 instructions = 1.6 µs at 25 MHz = 8 fifths.
  g_fifths += d * 8u;
  g_us += g_fifths / 5u;
  g_fifths %= 5u;
}

uint32_t instruction_clock_us() {
  read_counter();
  return g_us;
}

// 2 instructions per iteration (subs, bne), plus 3 around it.
__attribute__((noinline)) void known_loop(uint32_t iterations) {
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
}

pil::Decoder g_decoder;
uint8_t g_tx_seq = 0;

can::CanFrame g_can[kMaxTickMailboxes];
uint8_t g_can_count = 0;
uint8_t g_can_free = 0;

bool try_send(void*, const can::CanFrame& frame) {
  if (!can::valid(frame) || g_can_count >= g_can_free) return false;
  g_can[g_can_count++] = frame;
  return true;
}

#if UGV_TRACE
rt::TickLog<24> g_trace;
uint32_t g_trace_dropped = 0;
#endif

}  // namespace

void init(Node node, uint8_t slot_count) {
  TimerRegs& t = timer1();
  t.ctrl = 0;
  t.reload = 0xFFFFFFFFu;
  t.value = 0xFFFFFFFFu;
  t.ctrl = 0x1;  // enable, no interrupt
  g_last_count = t.value;
  rt::set_clock(&instruction_clock_us);
  asm volatile("cpsid i" ::: "memory");
  uart_init(kLinkUart, kLinkBaud, nullptr, nullptr);
  link_uart().ctrl = link_uart().ctrl | kUartRxIntEn;
  kNvicIser[0] = 1u << kLinkRxIrq;

  constexpr uint32_t kLoop = 100000;
  read_counter();
  const uint64_t c0 = g_counts;
  known_loop(kLoop);
  read_counter();
  const uint64_t counts = g_counts - c0;
  pil::Writer hello(pil::ToHost::Hello);
  hello.u8(static_cast<uint8_t>(node)).u8(slot_count).u32(2 * kLoop).u32(static_cast<uint32_t>(counts))
      .u32(kInstructionsPerTimerCount);
  send(hello);
}

uint64_t instructions() {
  read_counter();
  return g_counts * kInstructionsPerTimerCount;
}

const pil::Decoder& receive() {
  UartRegs& u = link_uart();
  for (;;) {
    while (u.state & kUartRxFull) {
      const uint8_t b = static_cast<uint8_t>(u.data);
      u.intstatus = kUartRxInt;
      kNvicIcpr[0] = 1u << kLinkRxIrq;
      if (g_decoder.feed(b)) return g_decoder;
    }
    // A byte arriving after the check leaves the interrupt pending: WFI returns.
    wait_for_interrupt();
  }
}

void send(pil::Writer& frame) {
  uint8_t out[pil::kMaxEncoded];
  const size_t n = frame.encode(g_tx_seq, out);
  if (n == 0) return;
  ++g_tx_seq;
  uart_write(kLinkUart, out, n);
}

void send_text(pil::ToHost type, const char* text) {
  // In pieces of at most one frame.
  size_t len = rt::string_length(text);
  do {
    const size_t n = len < pil::kMaxPayload ? len : pil::kMaxPayload;
    pil::Writer w(type);
    w.bytes(reinterpret_cast<const uint8_t*>(text), n);
    send(w);
    text += n;
    len -= n;
  } while (len > 0);
}

void fault(const char* text) { send_text(pil::ToHost::Fault, text); }

can::CanPort can_port() { return can::CanPort{nullptr, &try_send}; }

void begin_tick(uint8_t free_mailboxes) {
  g_can_count = 0;
  g_can_free = free_mailboxes < kMaxTickMailboxes ? free_mailboxes : kMaxTickMailboxes;
}

void flush_can() {
  for (uint8_t i = 0; i < g_can_count; ++i) {
    const can::CanFrame& f = g_can[i];
    pil::Writer w(pil::ToHost::CanTx);
    w.u16(f.id).u8(f.dlc).bytes(f.data, f.dlc);
    send(w);
  }
  g_can_count = 0;
}

void install_trace() {
#if UGV_TRACE
  g_trace.clear();
  rt::install_ticklog(&g_trace);
#endif
}

void flush_trace() {
#if UGV_TRACE
  g_trace_dropped += g_trace.dropped();
  size_t i = 0;
  while (i < g_trace.size()) {
    pil::Writer w(pil::ToHost::Trace);
    for (; i < g_trace.size() && w.room() >= rt::kTickRecordBytes; ++i) {
      const rt::TickRecord& r = g_trace.at(i);
      w.u32(r.tick).u16(r.duration_us).u8(r.slot).u8(r.machine).u8(r.edge);
    }
    send(w);
  }
  g_trace.clear();
#endif
}

uint32_t trace_dropped() {
#if UGV_TRACE
  return g_trace_dropped;
#else
  return 0;
#endif
}

void send_slot_stats(const rt::SchedulerCore& scheduler) {
  for (uint8_t i = 0; i < scheduler.slot_count(); ++i) {
    const rt::SlotStats& s = scheduler.stats(i);
    pil::Writer w(pil::ToHost::SlotStats);
    w.u8(i).u32(s.runs).u32(s.min_us).u32(s.max_us).u64(s.total_us).u32(s.overruns).u32(s.slips);
    send(w);
  }
}

void send_counter(uint8_t id, uint32_t value) {
  pil::Writer w(pil::ToHost::Counter);
  w.u8(id).u32(value);
  send(w);
}

void report_done() {
  const pil::LinkStats& s = g_decoder.stats();
  pil::Writer w(pil::ToHost::ReportDone);
  w.u32(s.dropped()).u32(s.seq_gaps).u32(trace_dropped());
  send(w);
}

}  // namespace ugv::boards::mps2::pil_board
