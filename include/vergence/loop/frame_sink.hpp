// Where the loop hands each stereo frame and what it saw in it; the frame hub implements it.
// The loop never encodes or waits: publish() only swaps a pointer under a short lock.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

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
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void publish(const rig::StereoFrame& frame, const Annotations& annotations) = 0;
};

}  // namespace vergence::loop
