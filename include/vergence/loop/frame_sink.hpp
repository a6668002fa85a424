// Where the loop hands each stereo frame and what it saw in it; the frame hub implements it.
// The loop never encodes or waits: publish() only swaps a pointer under a short lock.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vergence/rig/servo_controller.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::loop {

struct FaceBox {
  cv::Rect2d box;         // pixels
  cv::Point2d centre;     // sub-pixel
  bool tracked = false;   // found in the tracking window (else a full-frame search)
  double detect_ms = 0;
};

struct Annotations {
  std::uint64_t frame = 0;
  std::array<std::optional<FaceBox>, 2> faces;  // left, right
  std::optional<double> depth_mm;
  std::optional<double> depth_sigma_mm;
  bool converged = false;
  // What the loop decided on this frame, for recordings and their replay.
  std::string mode;
  bool processed = false;            // searched and controlled (else skipped while settling)
  rig::JointPositions targets_qus{};  // commanded after this frame, clamped
  std::array<double, 4> predicted_deg{};  // the motion model's horn angles at the exposure
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void publish(const rig::StereoFrame& frame, const Annotations& annotations) = 0;
};

}  // namespace vergence::loop
