// Placing the face photo so the detector's box centre lands on the target point.
#include "vergence/sim/face_billboard.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>
#include <vector>

#include "vergence/rig/image_file.hpp"

namespace vergence::sim {

FaceBillboard::FaceBillboard(const cv::Mat& photo, Anchor anchor, double face_width_mm)
    : plane_(TexturedPlane::make(photo, {0, 0, 0}, {1, 0, 0}, {0, 1, 0})),
      anchor_(anchor),
      face_width_mm_(face_width_mm) {
  if (photo.empty() || photo.type() != CV_8UC3) {
    throw std::invalid_argument("sim.face_image: need a BGR 8-bit image");
  }
  if (anchor.box_width_px <= 0 || face_width_mm <= 0) {
    throw std::invalid_argument("sim.face_width_mm: must be positive");
  }
}

FaceBillboard::Anchor FaceBillboard::astronautHeadAnchor() {
  // Calibrated once end to end (tests/data/PROVENANCE.md): rendered straight ahead at 150 to
  // 1500 mm, 640x480, haarcascade_frontalface_alt at 1.1 / 2 / Canny pruning on grey, and moved
  // until the mean box centre sat on the target and the mean box was 150 mm wide.
  return {{92.6, 101.5}, 99.2};
}

FaceBillboard FaceBillboard::astronautHead(const std::string& path, double face_width_mm) {
  return FaceBillboard(readFaceImage(path), astronautHeadAnchor(), face_width_mm);
}

cv::Mat FaceBillboard::readFaceImage(const std::string& path) {
  try {
    return rig::readImageFile(path);
  } catch (const rig::ImageFileError& e) {
    throw std::runtime_error(std::string("sim.face_image: ") + e.what());
  }
}

FaceBillboard::Anchor FaceBillboard::measureAnchor(const cv::Mat& photo,
                                                   const std::string& cascade_path) {
  cv::CascadeClassifier cascade(cascade_path);
  if (cascade.empty()) throw std::runtime_error("cannot load the cascade " + cascade_path);
  constexpr int kMargin = 60;
  cv::Point2d centre_sum{0, 0};
  double width_sum = 0;
  int found = 0;
  for (double scale : {0.35, 0.5, 0.7, 1.0, 1.4, 2.0}) {
    cv::Mat scaled, canvas, grey;
    cv::resize(photo, scaled, {}, scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::copyMakeBorder(scaled, canvas, kMargin, kMargin, kMargin, kMargin, cv::BORDER_CONSTANT,
                       cv::Scalar::all(128));
    cv::cvtColor(canvas, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect> boxes;
    cascade.detectMultiScale(grey, boxes, 1.1, 2, cv::CASCADE_DO_CANNY_PRUNING, {20, 20});
    if (boxes.empty()) continue;
    // The largest box is the face; smaller ones are false hits inside the photo.
    const cv::Rect box = *std::max_element(boxes.begin(), boxes.end(),
                                           [](auto& a, auto& b) { return a.area() < b.area(); });
    centre_sum += cv::Point2d((box.x + box.width / 2.0 - kMargin) / scale,
                              (box.y + box.height / 2.0 - kMargin) / scale);
    width_sum += box.width / scale;
    ++found;
  }
  if (found == 0) throw std::runtime_error("sim.face_image: the cascade finds no face in it");
  return {centre_sum / found, width_sum / found};
}

TexturedPlane FaceBillboard::planeAt(const cv::Vec3d& target_mm,
                                     const std::array<double, 3>& orientation_deg) const {
  // The photo's right is the viewer's right: a person facing the head shows it their face as
  // the photo shows it to us.
  const BoardAxes axes = facingAxes(target_mm, orientation_deg);
  const double s = mmPerTexturePixel();
  TexturedPlane plane = plane_;  // shares the pixels (cv::Mat is reference counted)
  plane.u_step = s * axes.right;
  plane.v_step = s * axes.down;
  plane.origin = target_mm - anchor_.centre.x * plane.u_step - anchor_.centre.y * plane.v_step;
  return plane;
}

}  // namespace vergence::sim
