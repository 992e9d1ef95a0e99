// master_node.elf: the master node on the Cortex-M3, ticked by SysTick at 1 kHz,
// with the thesis mission (Table 7.1) and the vehicle of the build (UGV_VEHICLE,
// default thesis-tank: nodes/master/default_vehicle.hpp) built in. Its CAN frames leave UART0 as
// SLCAN lines, since the emulated board has no CAN controller; the board has no
// quadrature counters or PWM timers either, so the encoder counts and the duties
// are plain variables here (a board with the peripherals reads and writes them
// in the two Board functions). Every 10 s the node's counters go to the
// semihosting console.
#include "boards/qemu_mps2_an385/board.hpp"
#include "boards/qemu_mps2_an385/slcan.hpp"
#include "nodes/master/default_vehicle.hpp"
#include "nodes/master/master_node.hpp"
#include "runtime/text.hpp"

namespace mps2 = ugv::boards::mps2;
namespace master = ugv::nodes::master;
namespace msg = ugv::msg;

namespace {
constexpr uint32_t kSlcanBaud = 115200;
constexpr size_t kSlcanBytesPerTick = kSlcanBaud / 10 / 1000 + 1;  // 8N1: 10 bits a byte
constexpr uint32_t kReportTicks = 10000;
char g_report[400];  // one status line

volatile uint16_t g_encoder_left = 0;
volatile uint16_t g_encoder_right = 0;
msg::PwmDuty g_duty{};

// The counters are the board's own: always fresh.
bool read_encoders(void*, msg::EncoderCounts& c) {
  c.left = g_encoder_left;
  c.right = g_encoder_right;
  return true;
}
void write_pwm(void*, const msg::PwmDuty& duty) { g_duty = duty; }

// The Config (1.5 KiB) lives on the stack while the node starts only.
__attribute__((noinline)) void start_node(uint32_t first) {
  master::Config config{};  // thesis mission
  master::apply_default_vehicle(config);
  master::start(first, mps2::slcan_port(0, kSlcanBaud), master::Board{nullptr, &read_encoders, &write_pwm}, config);
}
}  // namespace

int main() {
  mps2::init(1000);
  const uint32_t first = mps2::ticks() + 1;
  start_node(first);
  for (uint32_t tick = first;; ++tick) {
    while (static_cast<int32_t>(mps2::ticks() - tick) < 0) mps2::wait_for_interrupt();
    master::run_tick(tick, mps2::ticks());
    mps2::slcan_drain(kSlcanBytesPerTick);
    if ((tick - first) % kReportTicks == kReportTicks - 1) {
      ugv::rt::Text out(g_report, sizeof g_report);
      master::format_status(out);
      mps2::console_write(out.c_str());
    }
  }
}
