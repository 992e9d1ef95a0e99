#pragma once
// The Cortex-M3 board for QEMU's mps2-an385 machine: SysTick base tick, CMSDK
// UARTs with receive interrupts into rings, CMSDK timer 0 as a periodic
// interrupt source, semihosting for console, files and exit status.
#include <cstddef>
#include <cstdint>

#include "runtime/ring.hpp"

namespace ugv::boards::mps2 {

inline constexpr uint32_t kCpuHz = 25000000;  // AN385 system clock

// Starts SysTick at `tick_hz` and installs the runtime clock (microseconds).
void init(uint32_t tick_hz = 1000);
// Base ticks since init (incremented by the SysTick interrupt).
uint32_t ticks();
uint32_t clock_us();
// The deepest the stack has been since reset (its unused part keeps the paint
// the reset handler put there), in bytes.
uint32_t stack_used_bytes();
uint32_t stack_size_bytes();
inline constexpr uint32_t kStackPaint = 0x5AC35AC3u;
// Sleeps until the next interrupt.
void wait_for_interrupt();

// --- UARTs (CMSDK APB UART 0..4) --------------------------------------------
using RxPush = void (*)(void* context, uint8_t byte);
void uart_init(unsigned index, uint32_t baud, RxPush push, void* context);
template <size_t N>
void uart_init(unsigned index, uint32_t baud, rt::Ring<uint8_t, N>& rx) {
  uart_init(index, baud, [](void* c, uint8_t b) { static_cast<rt::Ring<uint8_t, N>*>(c)->push(b); },
            &rx);
}
void uart_write(unsigned index, const uint8_t* data, size_t size);
// Changes the bit rate of an initialised UART (BAUDDIV = system clock / baud,
// at least 16; at 750000 it is 33, 1 % fast). QEMU does not pace its UARTs by
// BAUDDIV; the register is set as the hardware needs it.
void uart_set_baud(unsigned index, uint32_t baud);

// --- Timer 0: a periodic interrupt calling `handler` every `period_cycles` ----
void timer0_start(uint32_t period_cycles, void (*handler)());
void timer0_stop();

// --- Semihosting ----------------------------------------------------------
void console_write(const char* text);
// Writes a whole file on the host (relative to QEMU's working directory).
bool host_file_write(const char* path, const uint8_t* data, size_t size);
class HostFile {
 public:
  explicit HostFile(const char* path);
  ~HostFile();
  bool ok() const { return handle_ >= 0; }
  bool write(const uint8_t* data, size_t size);

 private:
  int handle_;
};
// Host files through semihosting, one trap per call (SYS_OPEN, SYS_READ,
// SYS_WRITE). host_open returns a handle or -1; host_read blocks until the host
// has at least one byte (a FIFO delivers what is there), returns the bytes read,
// 0 at end of file, -1 on error; host_write returns whether all was written.
enum class HostMode : uint32_t { ReadBinary = 1, WriteBinary = 5 };
int host_open(const char* path, HostMode mode);
int host_read(int handle, uint8_t* data, size_t size);
bool host_write(int handle, const uint8_t* data, size_t size);
[[noreturn]] void exit(int status);

}  // namespace ugv::boards::mps2
