#include "boards/qemu_mps2_an385/board.hpp"

#include "runtime/clock.hpp"
#include "runtime/text.hpp"

namespace ugv::boards::mps2 {
namespace {

// --- Cortex-M3 system registers ---
struct SysTickRegs {
  volatile uint32_t csr, rvr, cvr, calib;
};
SysTickRegs& systick() { return *reinterpret_cast<SysTickRegs*>(0xE000E010u); }
volatile uint32_t* const kNvicIser = reinterpret_cast<volatile uint32_t*>(0xE000E100u);

// --- CMSDK APB UART ---
struct UartRegs {
  volatile uint32_t data, state, ctrl, intstatus, bauddiv;
};
constexpr uint32_t kUartBase[] = {0x40004000u, 0x40005000u, 0x40006000u, 0x40007000u, 0x40009000u};
constexpr unsigned kUartRxIrq[] = {0, 2, 4, 18, 20};
UartRegs& uart(unsigned i) { return *reinterpret_cast<UartRegs*>(kUartBase[i]); }
constexpr uint32_t kUartTxEn = 1u << 0, kUartRxEn = 1u << 1, kUartRxIntEn = 1u << 3;
constexpr uint32_t kUartTxFull = 1u << 0, kUartRxFull = 1u << 1;
constexpr uint32_t kUartRxInt = 1u << 1;
constexpr uint32_t kUartMinBauddiv = 16;  // the CMSDK UART's smallest divider

struct RxBinding {
  RxPush push = nullptr;
  void* context = nullptr;
};
RxBinding g_rx[5];

// --- CMSDK timer 0 ---
struct TimerRegs {
  volatile uint32_t ctrl, value, reload, intstatus;
};
TimerRegs& timer0() { return *reinterpret_cast<TimerRegs*>(0x40000000u); }
constexpr unsigned kTimer0Irq = 8;
void (*g_timer0_handler)() = nullptr;

volatile uint32_t g_ticks = 0;
uint32_t g_reload = 0;
uint32_t g_us_per_tick = 1000;

void nvic_enable(unsigned irq) { kNvicIser[irq / 32] = 1u << (irq % 32); }

void uart_rx_irq(unsigned i) {
  UartRegs& u = uart(i);
  while (u.state & kUartRxFull) {
    const uint8_t byte = static_cast<uint8_t>(u.data);
    if (g_rx[i].push != nullptr) g_rx[i].push(g_rx[i].context, byte);
  }
  u.intstatus = kUartRxInt;
}

// --- semihosting (ARM "bkpt 0xAB") ---
enum : int { kSysOpen = 0x01, kSysClose = 0x02, kSysWrite0 = 0x04, kSysWrite = 0x05, kSysRead = 0x06, kSysExit = 0x18 };
int semihost(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void init(uint32_t tick_hz) {
  g_reload = kCpuHz / tick_hz;
  g_us_per_tick = 1000000u / tick_hz;
  systick().rvr = g_reload - 1;
  systick().cvr = 0;
  systick().csr = 0x7;  // processor clock, interrupt, enable
  rt::set_clock(&clock_us);
}

uint32_t ticks() { return g_ticks; }

uint32_t clock_us() {
  uint32_t t, v;
  do {
    t = g_ticks;
    v = systick().cvr;
  } while (t != g_ticks);
  const uint32_t elapsed_cycles = (g_reload - 1) - v;
  return t * g_us_per_tick + elapsed_cycles / (kCpuHz / 1000000u);
}

extern "C" uint32_t _sstack, _estack;  // mps2_an385.ld

uint32_t stack_used_bytes() {
  const uint32_t* p = &_sstack;
  while (p < &_estack && *p == kStackPaint) ++p;
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&_estack) - reinterpret_cast<uintptr_t>(p));
}

uint32_t stack_size_bytes() {
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&_estack) - reinterpret_cast<uintptr_t>(&_sstack));
}

void wait_for_interrupt() { asm volatile("wfi"); }

void uart_init(unsigned index, uint32_t baud, RxPush push, void* context) {
  UartRegs& u = uart(index);
  g_rx[index] = RxBinding{push, context};
  u.bauddiv = kCpuHz / baud;
  u.ctrl = kUartTxEn | kUartRxEn | (push != nullptr ? kUartRxIntEn : 0u);
  if (push != nullptr) nvic_enable(kUartRxIrq[index]);
}

void uart_set_baud(unsigned index, uint32_t baud) {
  UartRegs& u = uart(index);
  uint32_t div = baud == 0 ? 0 : kCpuHz / baud;
  if (div < kUartMinBauddiv) div = kUartMinBauddiv;
  // The divider is changed with the UART disabled, between two bytes (the
  // caller switches between commands), then the UART resumes as it was.
  const uint32_t ctrl = u.ctrl;
  u.ctrl = ctrl & ~(kUartTxEn | kUartRxEn);
  u.bauddiv = div;
  u.ctrl = ctrl;
}

void uart_write(unsigned index, const uint8_t* data, size_t size) {
  UartRegs& u = uart(index);
  for (size_t i = 0; i < size; ++i) {
    while (u.state & kUartTxFull) {
    }
    u.data = data[i];
  }
}

void timer0_start(uint32_t period_cycles, void (*handler)()) {
  g_timer0_handler = handler;
  TimerRegs& t = timer0();
  t.ctrl = 0;
  t.reload = period_cycles;
  t.value = period_cycles;
  t.intstatus = 1;
  nvic_enable(kTimer0Irq);
  t.ctrl = 0x1 | 0x8;  // enable, interrupt enable
}

void timer0_stop() { timer0().ctrl = 0; }

void console_write(const char* text) { semihost(kSysWrite0, text); }

int host_open(const char* path, HostMode mode) {
  const uint32_t args[3] = {reinterpret_cast<uint32_t>(path), static_cast<uint32_t>(mode),
                            static_cast<uint32_t>(rt::string_length(path))};
  return semihost(kSysOpen, args);
}

int host_read(int handle, uint8_t* data, size_t size) {
  const uint32_t args[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(data),
                            static_cast<uint32_t>(size)};
  // SYS_READ answers the number of bytes it did not read.
  const int left = semihost(kSysRead, args);
  if (left < 0 || static_cast<size_t>(left) > size) return -1;
  return static_cast<int>(size - static_cast<size_t>(left));
}

bool host_write(int handle, const uint8_t* data, size_t size) {
  const uint32_t args[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(data),
                            static_cast<uint32_t>(size)};
  return semihost(kSysWrite, args) == 0;
}

HostFile::HostFile(const char* path) : handle_(host_open(path, HostMode::WriteBinary)) {}

HostFile::~HostFile() {
  if (handle_ >= 0) {
    const uint32_t args[1] = {static_cast<uint32_t>(handle_)};
    semihost(kSysClose, args);
  }
}

bool HostFile::write(const uint8_t* data, size_t size) { return handle_ >= 0 && host_write(handle_, data, size); }

bool host_file_write(const char* path, const uint8_t* data, size_t size) {
  HostFile f(path);
  return f.ok() && f.write(data, size);
}

void exit(int status) {
  // ADP_Stopped_ApplicationExit gives QEMU exit status 0, any other reason 1.
  const uint32_t reason = status == 0 ? 0x20026u : 0x20023u;
  semihost(kSysExit, reinterpret_cast<const void*>(reason));
  for (;;) {
  }
}

}  // namespace ugv::boards::mps2

// --- interrupt handlers ---
extern "C" {
void SysTick_Handler() { ugv::boards::mps2::g_ticks = ugv::boards::mps2::g_ticks + 1; }
void UART0RX_Handler() { ugv::boards::mps2::uart_rx_irq(0); }
void UART1RX_Handler() { ugv::boards::mps2::uart_rx_irq(1); }
void UART2RX_Handler() { ugv::boards::mps2::uart_rx_irq(2); }
void UART3RX_Handler() { ugv::boards::mps2::uart_rx_irq(3); }
void UART4RX_Handler() { ugv::boards::mps2::uart_rx_irq(4); }
void TIMER0_Handler() {
  ugv::boards::mps2::timer0().intstatus = 1;
  if (ugv::boards::mps2::g_timer0_handler != nullptr) ugv::boards::mps2::g_timer0_handler();
}
}
