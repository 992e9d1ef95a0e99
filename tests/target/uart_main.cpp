// uart_selftest.elf: bytes arriving on UART0 (QEMU's standard input) go through
// the receive interrupt into a Ring and are parsed by the demo LineParser; the
// set point of the last accepted line is printed and decides the exit status.
#include "boards/qemu_mps2_an385/board.hpp"
#include "machines/demo/line_parser.hpp"
#include "runtime/ring.hpp"
#include "runtime/text.hpp"

namespace mps2 = ugv::boards::mps2;

namespace {
ugv::rt::Ring<uint8_t, 64> g_rx;
ugv::demo::LineParser g_parser{"uart_line_parser"};
char g_text[128];
}  // namespace

int main() {
  mps2::init(1000);
  mps2::uart_init(0, 115200, g_rx);
  g_parser.set_inbox(&g_rx, 16);
  // 20 s: on a loaded host QEMU may take seconds to pass the first bytes on;
  // the loop ends as soon as both lines are in.
  const uint32_t deadline = mps2::ticks() + 20000;
  while (g_parser.lines() < 2 && static_cast<int32_t>(mps2::ticks() - deadline) < 0) {
    g_parser.release(ugv::rt::Release{mps2::ticks(), 1, 0});
    mps2::wait_for_interrupt();
  }
  ugv::rt::Text t(g_text, sizeof g_text);
  t.put("uart0: lines ").num(g_parser.lines()).put(", set point ").snum(g_parser.setpoint())
      .put(", ring overflows ").num(g_rx.overflows()).put('\n');
  mps2::console_write(t.c_str());
  return g_parser.lines() == 2 && g_parser.setpoint() == 77 ? 0 : 1;
}
