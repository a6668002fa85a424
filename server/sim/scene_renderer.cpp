// Plane-by-plane rendering with exact homographies; painter's order (room, furniture, target).
#include "vergence/sim/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace vergence::sim {

namespace {

constexpr double kNearMm = 10.0;  // closer than this to an eye is clipped away

// Sutherland-Hodgman against z >= near: what of the polygon lies in front of the camera.
std::vector<cv::Vec3d> clipToFront(const std::array<cv::Vec3d, 4>& corners) {
  std::vector<cv::Vec3d> out;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const cv::Vec3d& a = corners[i];
    const cv::Vec3d& b = corners[(i + 1) % corners.size()];
    const bool a_in = a[2] >= kNearMm, b_in = b[2] >= kNearMm;
    if (a_in) out.push_back(a);
    if (a_in != b_in) out.push_back(a + (b - a) * ((kNearMm - a[2]) / (b[2] - a[2])));
  }
  return out;
}

cv::Matx33d intrinsics(const geometry::CameraModel& camera) {
  return {camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1};
}

// Texture pixels per image pixel around `pixel` under the image -> texture map `inverse`.
double minification(const cv::Matx33d& inverse, cv::Point2d pixel) {
  const auto map = [&](double x, double y) {
    const cv::Vec3d t = inverse * cv::Vec3d(x, y, 1);
    return cv::Point2d(t[0] / t[2], t[1] / t[2]);
  };
  const cv::Point2d o = map(pixel.x, pixel.y);
  const cv::Point2d dx = map(pixel.x + 1, pixel.y) - o, dy = map(pixel.x, pixel.y + 1) - o;
  return std::sqrt(std::abs(dx.x * dy.y - dx.y * dy.x));
}

// The whole pixels an outline (pixel edges) touches.
cv::Rect pixelBounds(const std::vector<cv::Point2d>& outline) {
  double x0 = outline[0].x, y0 = outline[0].y, x1 = x0, y1 = y0;
  for (const cv::Point2d& p : outline) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  // Clamped first: a corner just in front of the near plane projects very far out.
  const auto whole = [](double v) { return static_cast<int>(std::clamp(v, -1e6, 1e6)); };
  return cv::Rect(cv::Point(whole(std::floor(x0)), whole(std::floor(y0))),
                  cv::Point(whole(std::ceil(x1)) + 1, whole(std::ceil(y1)) + 1));
}

// The pyramid level whose texels are about one pixel in the middle of the plane's box.
int mipLevel(const TexturedPlane& plane, const cv::Matx33d& to_image, const cv::Rect& roi) {
  const cv::Point2d middle(roi.x + roi.width / 2.0, roi.y + roi.height / 2.0);
  const double texels_per_pixel = minification(to_image.inv(), middle);
  const int top_level = static_cast<int>(plane.pyramid.size()) - 1;
  // Seen edge on, the map is singular: any level will do, and a NaN must not reach the cast.
  if (!std::isfinite(texels_per_pixel)) return 0;
  const int level = static_cast<int>(std::floor(std::log2(std::clamp(texels_per_pixel, 1.0, 1e6))));
  return std::clamp(level, 0, top_level);
}

// The pixels of `roi` inside the outline (pixel edges), rasterised with sub-pixel vertices.
cv::Mat outlineMask(const std::vector<cv::Point2d>& outline, const cv::Rect& roi) {
  constexpr int kShift = 4;
  std::vector<cv::Point> polygon;
  for (const cv::Point2d& p : outline) {
    polygon.emplace_back(static_cast<int>(std::lround((p.x - 0.5 - roi.x) * (1 << kShift))),
                         static_cast<int>(std::lround((p.y - 0.5 - roi.y) * (1 << kShift))));
  }
  cv::Mat mask(roi.size(), CV_8UC1, cv::Scalar(0));
  cv::fillConvexPoly(mask, polygon, cv::Scalar(255), cv::LINE_8, kShift);
  return mask;
}

// The pinhole camera with the same intrinsics on a canvas `margin` pixels larger on each side.
geometry::CameraModel pinholeCanvas(const geometry::CameraModel& camera, int margin) {
  CameraCalibration c{camera.fx(), camera.fy(), camera.cx() + margin, camera.cy() + margin, {}};
  return geometry::CameraModel::fromCalibration(camera.width() + 2 * margin,
                                                camera.height() + 2 * margin, c);
}

// For every pixel of a distorted image, the pinhole canvas pixel that shows the same ray:
// the planes are drawn through the pinhole (exact homographies), then bent once by a remap.
void distortionMaps(const geometry::CameraModel& camera, int margin, cv::Mat& map_x,
                    cv::Mat& map_y) {
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(camera.width()) * camera.height());
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) pixels.emplace_back(x + 0.5, y + 0.5);  // centres
  }
  const cv::Matx33d k = intrinsics(camera);
  std::vector<cv::Point2d> rays;
  cv::undistortPoints(pixels, rays, k, camera.distortion(), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-10));
  map_x.create(camera.height(), camera.width(), CV_32FC1);
  map_y.create(camera.height(), camera.width(), CV_32FC1);
  for (int y = 0, i = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x, ++i) {
      // Pinhole edges -> remap's centres.
      map_x.at<float>(y, x) =
          static_cast<float>(camera.fx() * rays[i].x + camera.cx() + margin - 0.5);
      map_y.at<float>(y, x) =
          static_cast<float>(camera.fy() * rays[i].y + camera.cy() + margin - 0.5);
    }
  }
}

}  // namespace

SceneRenderer::SceneRenderer(Scene scene, FaceBillboard face, double baseline_mm,
                             std::array<geometry::CameraModel, 2> eyes,
                             double optical_centre_ahead_mm, ChessboardTarget chessboard)
    : scene_(std::move(scene)),
      face_(std::move(face)),
      chessboard_(std::move(chessboard)),
      head_(baseline_mm, optical_centre_ahead_mm),
      eyes_(eyes) {
  for (int e = 0; e < 2; ++e) {
    if (eyes_[e].distortion().empty()) continue;
    const int margin = eyes_[e].width() / 8;
    pinhole_[e] = pinholeCanvas(eyes_[e], margin);
    distortionMaps(eyes_[e], margin, distort_x_[e], distort_y_[e]);
  }
}

cv::Mat SceneRenderer::render(const geometry::HeadAngles& physical, geometry::Eye eye,
                              const TargetView& target) const {
  const int e = static_cast<int>(eye);
  const geometry::CameraModel& cam = pinhole_[e] ? *pinhole_[e] : camera(eye);
  cv::Mat image(cam.height(), cam.width(), CV_8UC3, cv::Scalar::all(0));
  const geometry::Pose pose = head_.eyePose(physical, eye);
  for (const TexturedPlane& plane : scene_.planes()) drawPlane(image, plane, pose, cam);
  const TexturedPlane board =
      target.show == SimTargetShow::Chessboard
          ? chessboard_.planeAt(target.position_mm, target.orientation_deg)
          : face_.planeAt(target.position_mm, target.orientation_deg);
  drawPlane(image, board, pose, cam);
  if (!pinhole_[e]) return image;
  cv::Mat bent;
  cv::remap(image, bent, distort_x_[e], distort_y_[e], cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return bent;
}

std::optional<cv::Point2d> SceneRenderer::project(const geometry::HeadAngles& physical,
                                                  geometry::Eye eye,
                                                  const cv::Vec3d& point_mm) const {
  return camera(eye).project(head_.eyePose(physical, eye).toLocal(point_mm));
}

void SceneRenderer::drawPlane(cv::Mat& image, const TexturedPlane& plane,
                              const geometry::Pose& eye_pose, const geometry::CameraModel& camera) {
  std::array<cv::Vec3d, 4> corners = plane.corners();
  bool clipped = false;
  for (cv::Vec3d& c : corners) {
    c = eye_pose.toLocal(c);
    clipped = clipped || c[2] < kNearMm;
  }
  const std::vector<cv::Vec3d> front =
      clipped ? clipToFront(corners) : std::vector<cv::Vec3d>(corners.begin(), corners.end());
  if (front.size() < 3) return;
  const cv::Matx33d k = intrinsics(camera);
  std::vector<cv::Point2d> outline;
  for (const cv::Vec3d& c : front)
    outline.emplace_back(k(0, 0) * c[0] / c[2] + k(0, 2), k(1, 1) * c[1] / c[2] + k(1, 2));
  const cv::Rect roi = pixelBounds(outline) & cv::Rect(0, 0, image.cols, image.rows);
  if (roi.empty()) return;

  // Texture (level 0, pixel edges) -> image (pixel edges): K [R^T u, R^T v, R^T (o - c)].
  const cv::Matx33d rt = eye_pose.rotation.t();
  const cv::Vec3d cu = rt * plane.u_step, cv_ = rt * plane.v_step,
                  co = rt * (plane.origin - eye_pose.position);
  const cv::Matx33d to_image =
      k * cv::Matx33d(cu[0], cv_[0], co[0], cu[1], cv_[1], co[1], cu[2], cv_[2], co[2]);

  const int level = mipLevel(plane, to_image, roi);
  const cv::Mat& texture = plane.pyramid[static_cast<std::size_t>(level)];

  // warpPerspective speaks pixel centres. cv::pyrDown puts level-L centre i on level-0 centre
  // 2^L i, so level centres -> level-0 edges is u * 2^L + 0.5; image edges -> ROI centres.
  const double grow = std::ldexp(1.0, level);
  const cv::Matx33d from_level(grow, 0, 0.5, 0, grow, 0.5, 0, 0, 1);
  const cv::Matx33d to_roi(1, 0, -0.5 - roi.x, 0, 1, -0.5 - roi.y, 0, 0, 1);
  const cv::Matx33d h = to_roi * to_image * from_level;

  // The plane's outline decides which pixels it owns: the warp alone would drop the outer half
  // texel (bilinear taps outside the texture) and, for a plane through the near plane, paint
  // the backward extensions of rays with the part behind the eye.
  cv::Mat warped;
  cv::warpPerspective(texture, warped, h, roi.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const cv::Mat mask = outlineMask(outline, roi);
  cv::Mat target = image(roi);
  warped.copyTo(target, mask);
}

}  // namespace vergence::sim
