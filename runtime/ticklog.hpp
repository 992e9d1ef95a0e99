#pragma once
// TickLog: a fixed ring of compact binary transition records, the flight
// recorder of a node. Exists only when UGV_TRACE is on; with it off this header
// declares nothing, and no TickLog code or data reach the image.
//
// Serialised form (little endian), self-describing so any host can decode it:
//   "UGVTLOG1"
//   u8 slot_count,    then per slot: str name
//   u8 machine_count, then per machine (trace id order): str instance, str type,
//        u8 state_count, str state...; u8 edge_count, (u8 from, u8 to, str name)...
//   u32 record_count, u32 dropped, then records of 9 bytes:
//        u32 tick, u16 duration_us, u8 slot, u8 machine, u8 edge
//   str = u8 length + bytes.
#include <cstddef>
#include <cstdint>

#include "runtime/trace.hpp"

#if UGV_TRACE
#include "runtime/scheduler.hpp"

namespace ugv::rt {

struct TickRecord {
  uint32_t tick;
  uint16_t duration_us;  // release start to transition, saturated at 65535
  uint8_t slot;
  uint8_t machine;
  uint8_t edge;
};

inline constexpr size_t kTickRecordBytes = 9;
inline constexpr char kTickLogMagic[9] = "UGVTLOG1";

class TickLogBase {
 public:
  void record(const TickRecord& r);
  // Records held, oldest first; the oldest are overwritten when full.
  size_t size() const { return count_; }
  const TickRecord& at(size_t i) const;
  uint32_t dropped() const { return dropped_; }
  size_t capacity() const { return capacity_; }
  void clear();

 protected:
  TickLogBase(TickRecord* storage, size_t capacity) : storage_(storage), capacity_(capacity) {}

 private:
  TickRecord* storage_;
  size_t capacity_;
  size_t head_ = 0;
  size_t count_ = 0;
  uint32_t dropped_ = 0;
};

template <size_t N>
class TickLog final : public TickLogBase {
 public:
  TickLog() : TickLogBase(storage_, N) {}

 private:
  // Written before read (at(i) takes i < size()), so left as it comes: a log
  // sized for a whole mission costs memory only as records are written.
  TickRecord storage_[N];
};

// The log trace_transition() writes to (nullptr: tracing goes nowhere).
void install_ticklog(TickLogBase* log);

using ByteSink = void (*)(void* context, const uint8_t* data, size_t size);

// Serialises `log` with the dictionary of `scheduler`'s slots and machines.
void write_ticklog(const TickLogBase& log, const SchedulerCore& scheduler, ByteSink sink,
                   void* context);

}  // namespace ugv::rt
#endif
