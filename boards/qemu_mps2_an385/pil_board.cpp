#include "boards/qemu_mps2_an385/pil_board.hpp"

#include "boards/qemu_mps2_an385/board.hpp"
#include "runtime/clock.hpp"
#include "runtime/text.hpp"
#include "runtime/ticklog.hpp"

namespace ugv::boards::mps2::pil_board {
namespace {

// The link runs over two host FIFOs that the host creates in QEMU's working
// folder, read and written through semihosting. Each SYS_READ or SYS_WRITE is one
// synchronous trap that moves a whole buffer. (QEMU's CMSDK UART moves one byte
// per turn of its main loop, which made the LRF stream, ~22 kB per simulated
// second, the run's bottleneck.) The trap stops the core's clock under -icount:
// no instructions run while the host answers, so the slots' instruction counts
// and the run are the same as with any other link. A read blocks until the host
// has written; the FIFO is the flow control. No interrupt is involved: PRIMASK
// stays set, so no handler lands inside a slot.
constexpr const char* kToNode = "pil-to-node";
constexpr const char* kFromNode = "pil-from-node";
int g_rx_handle = -1, g_tx_handle = -1;
// What the last read brought that the decoder has not taken yet. Small: the RAM
// budgets are tight, and a tick's input is one or two reads of this.
uint8_t g_rx[64];
uint16_t g_rx_len = 0, g_rx_pos = 0;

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
  g_rx_handle = host_open(kToNode, HostMode::ReadBinary);
  g_tx_handle = host_open(kFromNode, HostMode::WriteBinary);
  if (g_rx_handle < 0 || g_tx_handle < 0) {
    console_write("pil_board: no link (the host creates the FIFOs pil-to-node and pil-from-node in QEMU's "
                  "working folder; semihosting must be enabled)\n");
    exit(1);
  }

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
  for (;;) {
    while (g_rx_pos < g_rx_len) {
      if (g_decoder.feed(g_rx[g_rx_pos++])) return g_decoder;
    }
    const int n = host_read(g_rx_handle, g_rx, sizeof g_rx);
    // End of file: the host closed the link, the run is over.
    if (n <= 0) exit(n == 0 ? 0 : 1);
    g_rx_len = static_cast<uint16_t>(n);
    g_rx_pos = 0;
  }
}

void send(pil::Writer& frame) {
  uint8_t out[pil::kMaxEncoded];
  const size_t n = frame.encode(g_tx_seq, out);
  if (n == 0) return;
  ++g_tx_seq;
  // One frame (≤ 246 bytes, less than PIPE_BUF) is written whole. A host that
  // has gone leaves nothing to report to.
  if (!host_write(g_tx_handle, out, n)) exit(1);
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
  w.u32(s.dropped()).u32(s.seq_gaps).u32(trace_dropped()).u32(stack_used_bytes()).u32(stack_size_bytes());
  send(w);
}

}  // namespace ugv::boards::mps2::pil_board
