// What every real camera reader does when a frame has arrived: the camera is up, one frame
// more, and its delivery rate measured over windows of a second.
#pragma once

#include <cstdint>

#include "vergence/rig/stereo_camera.hpp"

namespace vergence::rig {

class ArrivalMeter {
 public:
  // Marks `state` ok with one more frame, arrived at `arrival_s`; updates its fps once a
  // second. The caller holds whatever lock guards `state`.
  void arrived(CameraState& state, double arrival_s);

 private:
  double window_start_s_ = 0;
  std::uint64_t window_frames_ = 0;
};

}  // namespace vergence::rig
