#pragma once
// The master's inputs as messages on its own clock: the encoder counters the
// board reads, the compass headings and the laser scans the CAN receive slot
// takes off the bus (GPS fixes: gps_input.hpp). Each is a machine that owns the
// output the rest of the node reads, so that the node's channel table names it.
//
// EncoderInput (dead-reckoning slot, first): reads the two counters once per
// release and publishes them when the board has fresh ones; a release without
// them publishes nothing, so dead reckoning's pose of that release is not valid.
//
//   ┌──────────┐ first_counts ┌─────────┐
//   │ NoCounts │─────────────▶│ Reading │
//   └──────────┘              └─────────┘
//
// CompassInput and ScanInput (CAN receive slot): CanRx and the ScanReceiver call
// them with each compass_heading frame and each complete scan during the CAN
// receive release; they put the sample on the master's clock through the
// sensor node's NodeMonitor and publish it at once. Their own release only
// notes when that clock first becomes known.
//
//   ┌─────────┐ clock_known ┌───────┐
//   │ NoClock │────────────▶│ Ready │   (a sample before it is counted and dropped)
//   └─────────┘             └───────┘
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_rx.hpp"
#include "machines/can/node_monitor.hpp"
#include "machines/can/scan_codec.hpp"
#include "msg/messages.hpp"
#include "msg/scan.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::nodes::master {

// What the board supplies besides the CAN port.
struct Board {
  void* context = nullptr;
  // The two free-running quadrature counters, read once per dead-reckoning release.
  // False when the board has no fresh counts (encoders on another node whose
  // frames stopped): the pose is then not valid, and the controller stops the
  // vehicle within one control period.
  bool (*read_encoders)(void* context, msg::EncoderCounts& counts) = nullptr;
  // The four duties, written once per control release.
  void (*write_pwm)(void* context, const msg::PwmDuty& duty) = nullptr;
};

enum class EncoderInputState : uint8_t { NoCounts, Reading };

class EncoderInput final : public rt::PolledMachine<EncoderInput, EncoderInputState> {
 public:
  using State = EncoderInputState;
  static constexpr const char* kName = "master.encoder_input";
  static constexpr const char* kStateNames[] = {"NoCounts", "Reading"};
  static const rt::Rule<EncoderInput, State> kTable[1];

  EncoderInput(const Board& board, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::NoCounts), board_(board) {}

  rt::Out<msg::EncoderCounts> counts;

  // The last release had fresh counts.
  bool fresh() const { return fresh_; }
  uint32_t stale_releases() const { return stale_; }

  void on_release();

 private:
  bool got_counts() { return fresh_; }

  Board board_;
  bool fresh_ = false;
  uint32_t stale_ = 0;
};

inline constexpr rt::Rule<EncoderInput, EncoderInputState> EncoderInput::kTable[1] = {
    {State::NoCounts, State::Reading, "first_counts", &EncoderInput::got_counts, nullptr},
};

enum class ClockedInputState : uint8_t { NoClock, Ready };

class CompassInput final : public rt::PolledMachine<CompassInput, ClockedInputState> {
 public:
  using State = ClockedInputState;
  static constexpr const char* kName = "master.compass_input";
  static constexpr const char* kStateNames[] = {"NoClock", "Ready"};
  static const rt::Rule<CompassInput, State> kTable[1];

  CompassInput(const can::CanRx& rx, const can::NodeMonitor& compass_clock, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::NoClock), rx_(&rx), clock_(&compass_clock) {}

  rt::Out<msg::CompassSample> samples;

  // CanRx handler for compass_heading.
  static void handler(void* self, const can::CanFrame& frame) { static_cast<CompassInput*>(self)->on_frame(frame); }
  void on_frame(const can::CanFrame& frame);

  uint32_t accepted() const { return accepted_; }
  uint32_t before_clock() const { return before_clock_; }
  uint32_t malformed() const { return malformed_; }

 private:
  bool clock_known() { return clock_->clock_known(); }

  const can::CanRx* rx_;
  const can::NodeMonitor* clock_;
  uint32_t accepted_ = 0;
  uint32_t before_clock_ = 0;
  uint32_t malformed_ = 0;
};

inline constexpr rt::Rule<CompassInput, ClockedInputState> CompassInput::kTable[1] = {
    {State::NoClock, State::Ready, "clock_known", &CompassInput::clock_known, nullptr},
};

class ScanInput final : public rt::PolledMachine<ScanInput, ClockedInputState> {
 public:
  using State = ClockedInputState;
  static constexpr const char* kName = "master.scan_input";
  static constexpr const char* kStateNames[] = {"NoClock", "Ready"};
  static const rt::Rule<ScanInput, State> kTable[1];

  ScanInput(const can::CanRx& rx, const can::NodeMonitor& lrf_clock, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::NoClock), rx_(&rx), clock_(&lrf_clock) {}

  rt::Out<msg::Scan> scans;

  // The ScanReceiver's sink.
  static void sink(void* self, const can::LaserScan& scan) { static_cast<ScanInput*>(self)->on_scan(scan); }
  void on_scan(const can::LaserScan& scan);

  uint32_t received() const { return received_; }
  uint32_t unusable() const { return unusable_; }  // complete, but not a scan the mapper can take

 private:
  bool clock_known() { return clock_->clock_known(); }

  const can::CanRx* rx_;
  const can::NodeMonitor* clock_;
  uint32_t seq_ = 0;
  uint32_t received_ = 0;
  uint32_t unusable_ = 0;
};

inline constexpr rt::Rule<ScanInput, ClockedInputState> ScanInput::kTable[1] = {
    {State::NoClock, State::Ready, "clock_known", &ScanInput::clock_known, nullptr},
};

}  // namespace ugv::nodes::master
