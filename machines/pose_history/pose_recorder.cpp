#include "machines/pose_history/pose_recorder.hpp"

namespace ugv::pose_history {

void PoseRecorder::on_release() {
  pushed_ = false;
  if (pose.bound()) {
    const rt::Sample<msg::Pose>& s = pose.read(current_release().tick);
    // Without fresh encoder counts the pose is a guess: it is not history.
    if (s.seq != 0 && s.seq != last_seq_ && s.value.valid) {
      last_seq_ = s.seq;
      const PoseRecord record = record_of(s.value);
      pushed_ = history_->push(record);
      if (!pushed_ && state() == State::Stalled) {
        history_->clear();
        ++restarts_;
        pushed_ = history_->push(record);
      }
    }
  }
  if (pushed_) {
    quiet_releases_ = 0;
  } else if (quiet_releases_ < UINT16_MAX) {
    ++quiet_releases_;
  }
}

}  // namespace ugv::pose_history

UGV_REGISTER_MACHINE(ugv::pose_history::PoseRecorder);
