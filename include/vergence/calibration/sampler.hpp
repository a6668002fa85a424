// Takes one calibration sample: makes sure the head is fixated on the face (waiting for the
// loop to converge, at most a timeout), then averages the face point of each eye over a few
// frames at rest with the servos unchanged. Works on a loop that runs on its own thread (the
// server) and on one stepped by the caller (tools and tests) alike.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vergence/calibration/calibration_sample.hpp"
#include "vergence/control/control_context.hpp"
#include "vergence/loop/control_loop.hpp"

namespace vergence::calibration {

// Why a sample could not be taken; `status` is the HTTP answer the contract gives it.
class SampleError : public std::runtime_error {
 public:
  SampleError(int status, std::string error, const std::string& detail)
      : std::runtime_error(detail), status_(status), error_(std::move(error)) {}
  int status() const { return status_; }
  const std::string& error() const { return error_; }

 private:
  int status_;
  std::string error_;
};

struct SamplerOptions {
  double timeout_s = 20.0;   // the contract's limit for converging
  double no_face_s = 3.0;    // no face in either eye this long: nothing to calibrate on
  int settled_frames = 2;    // converged frames with unchanged servos before averaging starts
  // Frames averaged into the sample. A sample is a depth measurement at the pixel level: at
  // 250 mm and 150 cm, 0.1 px of disparity is 5 mm. On the seed-like simulated head 8 frames
  // left the vergence 0.04 deg off, 24 frames 0.024 deg, 48 frames 0.002 deg (eq. 5.1 of the
  // 250 mm geometric protocol 0.289, 0.201, 0.051 cm).
  int average_frames = 48;
  // A head that never holds still that long (a twitching loop, a slow camera) still gives a
  // sample at the timeout: its longest still run, when it has at least this many frames.
  int min_average_frames = 8;
  // After the fixation, the head turned this far either way with the eyes on the same spot
  // (they re-fixate in manual mode): the eyes then point asymmetrically at the same distance,
  // which tells their scales apart, where samples straight ahead only tell their sum (0: none).
  double pan_step_deg = 4.0;
  int pan_step_frames = 24;  // frames averaged at each step (the fixation again: average_frames)
  // The steps are taken while the whole sample has taken less than this; a step that would
  // end later is left out (the fit does without). A client waits for all of it, and the
  // contract promises an answer about when the convergence's 20 s are up.
  double budget_s = 20.0;
};

// Progress, for the caller that shows it: a short text.
using SampleProgress = std::function<void(const std::string&)>;

// Throws SampleError: 409 (manual mode; no face in view), 504 (did not converge in time).
CalibrationSample takeSample(loop::ControlLoop& loop, const cv::Vec3d& point_mm, bool straight_ahead,
                             const SamplerOptions& options = {}, const SampleProgress& progress = {});

// After takeSample: the pan steps of options.pan_step_deg (in manual mode, restored after),
// each a sample of the same face point, the first the fixation itself again (step 0) with the
// neck arriving from below as at the steps; the caller keeps that one instead of `main`. `nominal`: the configuration's head (its cameras steer
// the eyes back onto the face). Throws SampleError.
// `spent_s`: how long the fixation took (the steps share options.budget_s with it).
std::vector<CalibrationSample> takePanSteps(loop::ControlLoop& loop, const control::ControlContext& nominal,
                                            const CalibrationSample& main, const SamplerOptions& options = {},
                                            const SampleProgress& progress = {}, double spent_s = 0);

}  // namespace vergence::calibration
