// Reset, vector table and C++ start-up for the mps2-an385 Cortex-M3. No C
// library start files: .data is copied, .bss zeroed, constructors run, main.
#include <cstdint>

#include "boards/qemu_mps2_an385/board.hpp"

extern "C" {
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _sstack, _estack;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();

void Reset_Handler();
void Default_Handler();
void HardFault_Handler();
#define UGV_WEAK_HANDLER(name) void name() __attribute__((weak, alias("Default_Handler")))
UGV_WEAK_HANDLER(NMI_Handler);
UGV_WEAK_HANDLER(MemManage_Handler);
UGV_WEAK_HANDLER(BusFault_Handler);
UGV_WEAK_HANDLER(UsageFault_Handler);
UGV_WEAK_HANDLER(SVC_Handler);
UGV_WEAK_HANDLER(DebugMon_Handler);
UGV_WEAK_HANDLER(PendSV_Handler);
UGV_WEAK_HANDLER(SysTick_Handler);
UGV_WEAK_HANDLER(UART0RX_Handler);
UGV_WEAK_HANDLER(UART0TX_Handler);
UGV_WEAK_HANDLER(UART1RX_Handler);
UGV_WEAK_HANDLER(UART1TX_Handler);
UGV_WEAK_HANDLER(UART2RX_Handler);
UGV_WEAK_HANDLER(UART2TX_Handler);
UGV_WEAK_HANDLER(GPIO0_Handler);
UGV_WEAK_HANDLER(GPIO1_Handler);
UGV_WEAK_HANDLER(TIMER0_Handler);
UGV_WEAK_HANDLER(TIMER1_Handler);
UGV_WEAK_HANDLER(DUALTIMER_Handler);
UGV_WEAK_HANDLER(SPI_Handler);
UGV_WEAK_HANDLER(UARTOVF_Handler);
UGV_WEAK_HANDLER(ETHERNET_Handler);
UGV_WEAK_HANDLER(I2S_Handler);
UGV_WEAK_HANDLER(TSC_Handler);
UGV_WEAK_HANDLER(GPIO2_Handler);
UGV_WEAK_HANDLER(GPIO3_Handler);
UGV_WEAK_HANDLER(UART3RX_Handler);
UGV_WEAK_HANDLER(UART3TX_Handler);
UGV_WEAK_HANDLER(UART4RX_Handler);
UGV_WEAK_HANDLER(UART4TX_Handler);

// Pure virtual calls and static destructors never happen on the vehicle.
void __cxa_pure_virtual() { HardFault_Handler(); }
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
void* __dso_handle = nullptr;
}

using Handler = void (*)();

__attribute__((section(".isr_vector"), used)) const Handler kVectorTable[16 + 32] = {
    reinterpret_cast<Handler>(&_estack),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    SVC_Handler,
    DebugMon_Handler,
    nullptr,
    PendSV_Handler,
    SysTick_Handler,
    // AN385 external interrupts
    UART0RX_Handler,   // 0
    UART0TX_Handler,   // 1
    UART1RX_Handler,   // 2
    UART1TX_Handler,   // 3
    UART2RX_Handler,   // 4
    UART2TX_Handler,   // 5
    GPIO0_Handler,     // 6
    GPIO1_Handler,     // 7
    TIMER0_Handler,    // 8
    TIMER1_Handler,    // 9
    DUALTIMER_Handler, // 10
    SPI_Handler,       // 11
    UARTOVF_Handler,   // 12
    ETHERNET_Handler,  // 13
    I2S_Handler,       // 14
    TSC_Handler,       // 15
    GPIO2_Handler,     // 16
    GPIO3_Handler,     // 17
    UART3RX_Handler,   // 18
    UART3TX_Handler,   // 19
    UART4RX_Handler,   // 20
    UART4TX_Handler,   // 21
};

// The stack below the reset handler's frame is painted, so that the deepest
// use can be read off later (stack_used_bytes).
extern "C" void Reset_Handler() {
  uint32_t* const sp = static_cast<uint32_t*>(__builtin_frame_address(0));
  for (uint32_t* p = &_sstack; p < sp - 16; ++p) *p = ugv::boards::mps2::kStackPaint;
  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (auto* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  ugv::boards::mps2::exit(main());
}

namespace {
void put_hex(char* out, uint32_t v) {
  for (int i = 7; i >= 0; --i, v >>= 4) out[i] = "0123456789abcdef"[v & 0xF];
}
}  // namespace

// The stacked PC and LR and the fault status registers, for arm-none-eabi-addr2line.
extern "C" void hard_fault_report(const uint32_t* frame) {
  const volatile uint32_t* const scb = reinterpret_cast<const volatile uint32_t*>(0xE000ED28u);  // CFSR
  char line[] = "HARD FAULT pc ........ lr ........ sp ........ cfsr ........ hfsr ........ bfar ........\n";
  put_hex(line + 14, frame[6]);
  put_hex(line + 26, frame[5]);
  put_hex(line + 38, reinterpret_cast<uint32_t>(frame));
  put_hex(line + 52, scb[0]);
  put_hex(line + 66, scb[1]);
  put_hex(line + 80, scb[4]);
  ugv::boards::mps2::console_write(line);
  ugv::boards::mps2::exit(3);
}

extern "C" __attribute__((naked)) void HardFault_Handler() {
  asm volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b hard_fault_report\n");
}

extern "C" void Default_Handler() {
  ugv::boards::mps2::console_write("unexpected interrupt\n");
  ugv::boards::mps2::exit(4);
}
