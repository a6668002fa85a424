// A frame's arrival in a camera's state: ok, counted, and the rate over the last second.
#include "vergence/rig/arrival_meter.hpp"

namespace vergence::rig {

void ArrivalMeter::arrived(CameraState& state, double arrival_s) {
  state.ok = true;
  state.error.clear();
  ++state.frames;
  ++window_frames_;
  if (arrival_s - window_start_s_ >= 1.0) {
    state.fps = window_frames_ / (arrival_s - window_start_s_);
    window_start_s_ = arrival_s;
    window_frames_ = 0;
  }
}

}  // namespace vergence::rig
