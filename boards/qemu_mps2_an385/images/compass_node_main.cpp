// compass_node.elf: the compass node on the Cortex-M3, ticked by SysTick at
// 1 kHz. The compass is on UART1 (4800 baud is the NMEA 0183 default; many
// compasses run 38400 — set kCompassBaud to the unit's); the node's CAN frames
// leave UART0 as SLCAN lines, since the emulated board has no CAN controller.
// Every 10 s the node's counters go to the semihosting console.
#include "boards/qemu_mps2_an385/board.hpp"
#include "boards/qemu_mps2_an385/slcan.hpp"
#include "nodes/compass/compass_node.hpp"
#include "runtime/text.hpp"

namespace mps2 = ugv::boards::mps2;
namespace compass = ugv::nodes::compass;

namespace {
constexpr uint32_t kCompassBaud = 38400;
constexpr uint32_t kSlcanBaud = 115200;
constexpr size_t kSlcanBytesPerTick = kSlcanBaud / 10 / 1000 + 1;  // 8N1: 10 bits a byte
constexpr uint32_t kReportTicks = 10000;
char g_report[320];  // one status line
}  // namespace

int main() {
  mps2::init(1000);
  const uint32_t first = mps2::ticks() + 1;
  compass::start(first, mps2::slcan_port(0, kSlcanBaud));
  mps2::uart_init(1, kCompassBaud, compass::uart_rx());
  for (uint32_t tick = first;; ++tick) {
    while (static_cast<int32_t>(mps2::ticks() - tick) < 0) mps2::wait_for_interrupt();
    compass::run_tick(tick, mps2::ticks());
    mps2::slcan_drain(kSlcanBytesPerTick);
    if ((tick - first) % kReportTicks == kReportTicks - 1) {
      ugv::rt::Text out(g_report, sizeof g_report);
      compass::format_status(out);
      mps2::console_write(out.c_str());
    }
  }
}
