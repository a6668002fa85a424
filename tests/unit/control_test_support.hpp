// Synthetic observations for the controller tests: a point projected into both eyes.
#pragma once

#include <optional>

#include "vergence/config/config.hpp"
#include "vergence/control/control_context.hpp"
#include "vergence/vision/stereo_face_finder.hpp"

namespace vergence::control::testing {

inline ControlContext defaultContext(double baseline_mm = 100) {
  Config config;
  config.rig.baseline_mm = baseline_mm;
  return ControlContext::fromConfig(config);
}

inline std::optional<cv::Point2d> projectInto(const ControlContext& c, const geometry::HeadAngles& a,
                                              geometry::Eye eye, const cv::Vec3d& point) {
  return c.camera(eye).project(c.head.eyePose(a, eye).toLocal(point));
}

// Both eyes' faces for a face centre at `point` (box 60 px, as a detector would report it).
inline vision::StereoFaces observe(const ControlContext& c, const geometry::HeadAngles& a,
                                   const cv::Vec3d& point, double box_px = 60) {
  vision::StereoFaces faces;
  for (int eye = 0; eye < 2; ++eye) {
    const auto p = projectInto(c, a, static_cast<geometry::Eye>(eye), point);
    if (!p || p->x < 0 || p->y < 0 || p->x > c.cameras[eye].width() || p->y > c.cameras[eye].height()) continue;
    vision::FaceMeasurement face;
    face.box = cv::Rect2d(p->x - box_px / 2, p->y - box_px / 2, box_px, box_px);
    face.centre = *p;
    face.neighbours = 20;
    faces.eyes[eye] = face;
  }
  return faces;
}

}  // namespace vergence::control::testing
