// Renders one eye's view of the room and the face from the physical joint angles: each plane
// is mapped into the frame by its exact homography (cv::warpPerspective into the plane's
// bounding box), planes crossing the camera's near plane are clipped, distant ones mip-mapped.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>

#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/sim/chessboard_target.hpp"
#include "vergence/sim/face_billboard.hpp"
#include "vergence/sim/scene.hpp"
#include "vergence/sim/target_view.hpp"

namespace vergence::sim {

class SceneRenderer {
 public:
  // `eyes`: the true cameras (the error profile's FoV, principal point, distortion);
  // `optical_centre_ahead_mm`: where the true optical centres sit ahead of their axes;
  // `chessboard`: what the target shows when it is not the face.
  SceneRenderer(Scene scene, FaceBillboard face, double baseline_mm,
                std::array<geometry::CameraModel, 2> eyes, double optical_centre_ahead_mm = 0,
                ChessboardTarget chessboard = ChessboardTarget(SimChessboardConfig{}));

  // BGR 8 bit at the eye's size, before any sensor effects (noise, blur).
  cv::Mat render(const geometry::HeadAngles& physical, geometry::Eye eye,
                 const TargetView& target) const;
  // The face, unturned, at `target_mm`.
  cv::Mat render(const geometry::HeadAngles& physical, geometry::Eye eye,
                 const cv::Vec3d& target_mm) const {
    return render(physical, eye, TargetView{target_mm});
  }
  // Where this renderer puts a point of the base frame (pixel edges, as CameraModel).
  std::optional<cv::Point2d> project(const geometry::HeadAngles& physical, geometry::Eye eye,
                                     const cv::Vec3d& point_mm) const;

  // Draws one plane over `image` as seen from `eye_pose` through `camera`.
  static void drawPlane(cv::Mat& image, const TexturedPlane& plane, const geometry::Pose& eye_pose,
                        const geometry::CameraModel& camera);

  const geometry::CameraModel& camera(geometry::Eye eye) const {
    return eyes_[static_cast<int>(eye)];
  }
  const geometry::HeadKinematics& head() const { return head_; }
  const FaceBillboard& face() const { return face_; }
  const ChessboardTarget& chessboard() const { return chessboard_; }

 private:
  Scene scene_;
  FaceBillboard face_;
  ChessboardTarget chessboard_;
  geometry::HeadKinematics head_;
  std::array<geometry::CameraModel, 2> eyes_;
  // Per eye, for a lens with distortion: the pinhole camera drawn first (the same intrinsics
  // on a canvas with a margin, since a barrel lens sees beyond the pinhole's frame) and where
  // each output pixel looks in it (OpenCV remap maps, pixel centres). Empty for a pinhole lens.
  std::array<std::optional<geometry::CameraModel>, 2> pinhole_;
  std::array<cv::Mat, 2> distort_x_, distort_y_;
};

}  // namespace vergence::sim
