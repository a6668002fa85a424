// One observation of the face at a known place, as calibration needs it: the servo targets the
// head held, and where each eye saw the face point (sub-pixel, averaged over several frames at
// rest). The residual matters: the image shows where an eye really points.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "vergence/rig/servo_controller.hpp"

namespace vergence::calibration {

struct CalibrationSample {
  cv::Vec3d point_mm{0, 0, 0};             // the known place, head (base) frame
  bool straight_ahead = true;              // given as distance_mm (at (0, 0, D))
  rig::JointPositions targets{};           // what the Maestro was sending
  // The face point the loop holds in each eye (sub-pixel, the same spot of the face in both:
  // it measures the vergence), mean over `frames`, and its spread over them.
  std::array<cv::Point2d, 2> centres;
  std::array<double, 2> spread_px{};
  // The detector's box centre per eye, mean over the frames: noisier, but it is where the
  // face's centre is (the held point is wherever the face was first seen), so it tells each
  // eye's direction on its own.
  std::array<cv::Point2d, 2> box_centres;
  std::array<double, 2> box_spread_px{};
  int frames = 0;
  std::string recorded_at;                 // ISO 8601, UTC
  // Samples of one face point share a group (a fixation and its pan steps): the spot the loop
  // holds is the same, so its unknown place on the face is one unknown for all of them.
  int group = 0;
  double pan_step_deg = 0;                 // 0: the fixation itself
};

}  // namespace vergence::calibration
