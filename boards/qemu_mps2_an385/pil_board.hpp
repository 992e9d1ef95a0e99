#pragma once
// The processor-in-the-loop variant of the board: a node's serial ports and CAN
// controller are routed through one link (boards/pil/link.hpp), two host FIFOs
// read and written by semihosting (pil_board.cpp says why), to the host simulation, which supplies the world, the sensors and the bus and advances
// the node one base tick at a time. On the vehicle the same node code meets the
// real UARTs and CAN controller instead.
//
// Time. The node's logical clock is the tick the host gives it; SysTick is not
// started (its interrupts would land inside slots). The runtime clock that times
// the slots is CMSDK timer 1, free running at the 25 MHz system clock of virtual
// time. Under `qemu -icount shift=0` one instruction takes 1 ns of virtual time,
// so one timer count is 40 instructions; the clock returns microseconds of a
// 25 MHz core executing one instruction per cycle, i.e. instructions / 25 (slot
// budgets keep their meaning). calibrate() checks the conversion against a loop
// of known length and reports it in Hello.
#include <cstddef>
#include <cstdint>

#include "boards/pil/link.hpp"
#include "machines/can/can_frame.hpp"
#include "machines/can/can_tx.hpp"
#include "runtime/scheduler.hpp"

namespace ugv::boards::mps2::pil_board {

inline constexpr uint32_t kInstructionsPerTimerCount = 40;  // 1 ns per instruction, 25 MHz timer
inline constexpr uint32_t kMaxTickMailboxes = 3;

enum class Node : uint8_t { Compass = 1, GpsLrf = 2, Master = 3 };

// Opens the link, installs the instruction clock, calibrates it and sends Hello.
void init(Node node, uint8_t slot_count);

// Waits for the next good frame from the host; valid until the next call.
const pil::Decoder& receive();
void send(pil::Writer& frame);
void send_text(pil::ToHost type, const char* text);
void fault(const char* text);

// The node's CAN port: takes as many valid frames as the host's bus had free
// mailboxes for this node at the tick (as the bus would), and holds them until
// flush_can() sends them.
can::CanPort can_port();
void begin_tick(uint8_t free_mailboxes);
void flush_can();

// Trace records of the tick go to the host (UGV_TRACE); returns those lost.
void install_trace();
void flush_trace();
uint32_t trace_dropped();

// Slot statistics of `scheduler`, then the link's counters.
void send_slot_stats(const rt::SchedulerCore& scheduler);
void send_counter(uint8_t id, uint32_t value);
void report_done();

// Instructions since init (timer counts × 40).
uint64_t instructions();

}  // namespace ugv::boards::mps2::pil_board
