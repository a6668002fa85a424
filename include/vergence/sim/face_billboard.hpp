// The target: a frontal face photo on a flat board that always faces the head. It knows where
// the Haar cascade's box sits on the photo, so the board is placed with that box's centre on
// the target point and scaled so that box is face_width_mm wide.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "vergence/sim/target_view.hpp"
#include "vergence/sim/textured_plane.hpp"

namespace vergence::sim {

class FaceBillboard {
 public:
  // The detector's box on the photo, texture pixels (edges): its centre and its width.
  struct Anchor {
    cv::Point2d centre;
    double box_width_px = 0;
  };

  FaceBillboard(const cv::Mat& photo, Anchor anchor, double face_width_mm);

  // tests/data/astronaut-head.png with its anchor as measured (tests/data/PROVENANCE.md).
  static FaceBillboard astronautHead(const std::string& path, double face_width_mm);
  static Anchor astronautHeadAnchor();
  // The photo as BGR (PNG or JPEG); throws std::runtime_error naming sim.face_image and the file.
  static cv::Mat readFaceImage(const std::string& path);
  // The anchor of any photo, measured with the cascade at several scales (the box moves a
  // little from scale to scale); throws std::runtime_error when no face is found.
  static Anchor measureAnchor(const cv::Mat& photo, const std::string& cascade_path);

  // The board for a target at `target_mm`, its normal toward the base frame's origin and its
  // rows level (texture down = the base frame's y, made perpendicular to the normal), then
  // turned by `orientation_deg` (facingAxes).
  TexturedPlane planeAt(const cv::Vec3d& target_mm,
                        const std::array<double, 3>& orientation_deg = {0, 0, 0}) const;
  const Anchor& anchor() const { return anchor_; }
  double mmPerTexturePixel() const { return face_width_mm_ / anchor_.box_width_px; }

 private:
  TexturedPlane plane_;  // texture and pyramid, placed per frame by planeAt
  Anchor anchor_;
  double face_width_mm_;
};

}  // namespace vergence::sim
