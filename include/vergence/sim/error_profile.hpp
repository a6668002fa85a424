// How the simulated head differs from what its configuration says: FoV, principal point and
// radial distortion per eye, where the optical centres sit on their axes, servo neutral and
// scale, deadband, sensor noise, blur and latency. Drawn once from sim.seed, so calibration has
// something real (and repeatable) to find. Only the simulator reads it: it is the truth.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/geometry/camera_model.hpp"
#include "vergence/geometry/head_kinematics.hpp"

namespace vergence::sim {

struct ErrorProfile {
  std::string name = "ideal";                  // ideal | seed-like
  std::array<double, 2> hfov_error_deg{};      // per eye (left, right): true = configured + this
  std::array<double, 4> neutral_offset_deg{};  // per joint: the physical angle at nominal neutral
  std::array<double, 4> scale_error{};         // per joint: true qus/deg = nominal * (1 + this)
  std::array<double, 4> deadband_qus{};        // per joint, total width
  double noise_sigma = 0;                      // grey levels, Gaussian per pixel and channel
  double blur_sigma = 0;                       // pixels, Gaussian
  int latency_frames = 0;                      // frames between exposure and delivery
  double latency_ms = 0;                       // and this on top
  std::array<cv::Point2d, 2> principal_point_offset_px{};  // per eye, from the image centre
  std::array<std::array<double, 2>, 2> radial_k{};          // per eye: k1, k2 (OpenCV model)
  double optical_centre_ahead_error_mm = 0;    // true = rig.optical_centre_ahead_mm + this

  // From sim.profile, sim.seed and the overrides; throws std::invalid_argument naming
  // sim.profile for an unknown name.
  static ErrorProfile fromConfig(const Config& config);

  double trueHfovDeg(double configured_hfov_deg, geometry::Eye eye) const;
  // The eye's real camera: the true FoV, principal point and distortion.
  geometry::CameraModel trueCamera(const CamerasConfig& cameras, geometry::Eye eye) const;
  double trueOpticalCentreAheadMm(const RigConfig& rig) const;
  // The horn's real angle: the contract's mapping with the true neutral and scale.
  double physicalAngle(const JointConfig& nominal, Joint joint, double horn_qus) const;
  // All four joints from their horns (indexed by Joint).
  geometry::HeadAngles physicalAngles(const ServosConfig& servos,
                                      const std::array<double, 4>& horn_qus_by_joint) const;
};

}  // namespace vergence::sim
