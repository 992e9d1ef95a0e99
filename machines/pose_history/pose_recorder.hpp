#pragma once
// PoseRecorder: polled at the dead-reckoning rate, right after dead reckoning in
// the same slot. Appends each next pose (next sequence number on its input) to the
// pose history and tells whether the history is still being fed.
//
//   ┌───────┐ first_pose ┌───────────┐ stall (no next pose for ┌─────────┐
//   │ Empty │──────────▶│ Recording │──────────────────────▶│ Stalled │
//   └───────┘            └───────────┘  stall_releases)      └─────────┘
//                               ▲              resume (next pose)  │
//                               └─────────────────────────────────┘
//
// A pose that is not newer than the newest is refused by the history (counted
// there). After a stall such a pose means the pose source restarted its clock:
// the old poses cannot be joined to the next ones, so the history starts again.
#include <cstdint>

#include "machines/pose_history/pose_history.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::pose_history {

enum class RecorderState : uint8_t { Empty, Recording, Stalled };

class PoseRecorder final : public rt::PolledMachine<PoseRecorder, RecorderState> {
 public:
  using State = RecorderState;
  static constexpr const char* kName = "pose_history.recorder";
  static constexpr const char* kStateNames[] = {"Empty", "Recording", "Stalled"};
  static const rt::Rule<PoseRecorder, State> kTable[3];

  explicit PoseRecorder(PoseHistory& history, uint16_t stall_releases = 5,
                        const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Empty),
        history_(&history),
        stall_releases_(stall_releases) {}

  // Dead reckoning's pose: each valid one not seen before goes into the history (on the
  // master's clock in microseconds, tick · kTickUs).
  rt::In<msg::Pose> pose;
  static constexpr auto kInputs = rt::inputs(&PoseRecorder::pose);

  // Whether the history is being fed (guidance and safety stop on a stalled pose).
  bool fresh() const { return state() == State::Recording; }
  uint32_t restarts() const { return restarts_; }

  void on_release();

 private:
  bool got_pose() { return pushed_; }
  bool stalled() { return quiet_releases_ >= stall_releases_; }

  PoseHistory* history_;
  uint16_t stall_releases_;
  uint16_t quiet_releases_ = 0;
  uint32_t last_seq_ = 0;
  uint32_t restarts_ = 0;
  bool pushed_ = false;
};

inline constexpr rt::Rule<PoseRecorder, RecorderState> PoseRecorder::kTable[3] = {
    {State::Empty, State::Recording, "first_pose", &PoseRecorder::got_pose, nullptr},
    {State::Recording, State::Stalled, "stall", &PoseRecorder::stalled, nullptr},
    {State::Stalled, State::Recording, "resume", &PoseRecorder::got_pose, nullptr},
};

}  // namespace ugv::pose_history
