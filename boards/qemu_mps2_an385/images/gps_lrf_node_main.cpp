// gps_lrf_node.elf: the gps_lrf node on the Cortex-M3, ticked by SysTick at
// 1 kHz. GPS on UART1, the Hokuyo URG-04LX on UART2 (its commands are drained
// from the node's transmit ring every tick; its bit rate is set by the node's
// SCIP driver, which moves the line from the sensor's power-on 115200 to
// 750000 baud); the node's CAN frames leave UART0 as SLCAN lines, since the
// emulated board has no CAN controller. Every 10 s the node's counters go to
// the semihosting console.
#include "boards/qemu_mps2_an385/board.hpp"
#include "boards/qemu_mps2_an385/slcan.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"
#include "runtime/text.hpp"

namespace mps2 = ugv::boards::mps2;
namespace node = ugv::nodes::gps_lrf;

namespace {
constexpr uint32_t kGpsBaud = 38400;
constexpr uint32_t kLrfPowerOnBaud = 115200;  // URG-04LX RS-232 until the driver's SS
constexpr uint32_t kSlcanBaud = 115200;
constexpr size_t kSlcanBytesPerTick = kSlcanBaud / 10 / 1000 + 1;  // 8N1: 10 bits a byte
constexpr uint32_t kReportTicks = 10000;
char g_report[320];  // one status line

void drain_lrf_tx() {
  uint8_t chunk[16];
  size_t n = 0;
  while (n < sizeof chunk && node::lrf_tx().pop(chunk[n])) ++n;
  if (n != 0) mps2::uart_write(2, chunk, n);
}
}  // namespace

int main() {
  mps2::init(1000);
  const uint32_t first = mps2::ticks() + 1;
  node::Config config;
  config.lrf_bitrate = {nullptr, [](void*, uint32_t bitrate) { mps2::uart_set_baud(2, bitrate); }};
  node::start(first, mps2::slcan_port(0, kSlcanBaud), config);
  mps2::uart_init(1, kGpsBaud, node::gps_rx());
  mps2::uart_init(2, kLrfPowerOnBaud, node::lrf_rx());
  for (uint32_t tick = first;; ++tick) {
    while (static_cast<int32_t>(mps2::ticks() - tick) < 0) mps2::wait_for_interrupt();
    node::run_tick(tick, mps2::ticks());
    drain_lrf_tx();
    mps2::slcan_drain(kSlcanBytesPerTick);
    if ((tick - first) % kReportTicks == kReportTicks - 1) {
      ugv::rt::Text out(g_report, sizeof g_report);
      node::format_status(out);
      mps2::console_write(out.c_str());
    }
  }
}
