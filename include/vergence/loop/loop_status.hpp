// The control loop's state as readers see it: a copy taken under a short lock, never a view.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "vergence/loop/frame_sink.hpp"
#include "vergence/rig/servo_controller.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::loop {

struct JointStatus {
  int position_qus = 0;     // commanded target
  double angle_deg = 0;     // the contract's nominal angle of that target
  double calibrated_angle_deg = 0;  // the physical angle calibration says it gives
  bool at_limit = false;    // the controller asked for more than the limits allow
  bool below_deadband = false;  // the last correction was smaller than the deadband
  std::uint64_t moves = 0;      // commands that changed this joint's target
};

// A channel limit stored in the Maestro's own settings, found by reading the pulses back: the
// Maestro sent limit_qus where the loop asked for commanded_qus.
struct StoredLimit {
  Joint joint = Joint::Pan;
  int channel = 0;
  int limit_qus = 0;
  bool upper = true;         // its maximum (else its minimum)
  int commanded_qus = 0;
  int configured_qus = 0;    // the configuration's max_qus (min_qus) for the joint
};

struct DepthSample {
  double time_s = 0;
  double depth_mm = 0;         // general triangulation incl. residual disparity
  double sigma_mm = 0;
  std::optional<double> seed_depth_mm;  // Algorithm 4 from the servo angles
};

// What the loop's latency learning (latency_learner.hpp) knows of one camera: the moves its
// vote holds, the range most of them agree on, and what it applied.
struct LatencyLearningStatus {
  bool learning = false;       // the camera's latency is the learner's to set
  bool checking = false;       // a configured latency, timed against the moves all the same
  bool contradicted = false;   // and the moves put it well outside (the log names the key)
  // or they bear it out; until then its frames are timed as if it were unknown
  bool confirmed = false;
  // The configured value the moves contradicted, since replaced by what they say.
  std::optional<double> replaced_configured_ms;
  std::uint64_t moves = 0;     // moves in the vote
  std::uint64_t agreeing = 0;  // of those, the ones the consensus rests on
  std::optional<double> low_ms;   // the consensus: the latency is above this
  std::optional<double> high_ms;  // and at most this (what is applied: too long is the safe side)
  std::optional<double> applied_ms;
};

struct LoopStatus {
  std::string mode;
  bool converged = false;
  std::uint64_t frame = 0;
  double loop_hz = 0;
  std::optional<double> depth_mm;
  std::optional<double> depth_sigma_mm;
  std::optional<double> seed_depth_mm;
  std::optional<cv::Vec3d> fixation_mm;
  std::array<JointStatus, 4> servos{};
  std::array<std::optional<FaceBox>, 2> faces;
  std::string target = "searching";  // searching | tracking | lost
  // The last frame was exposed before the servos settled: skipped, or measured while moving.
  bool settling = false;
  // Exposure to command, last cycle: the camera's own delay (its pipeline, a simulated eye's
  // rendering) and the server's work together.
  double latency_ms = 0;
  // The later eye's arrival to the command (or to the cycle's end when none was sent), last
  // cycle: the server's own share, waiting for the loop included, which no camera can hide.
  double command_latency_ms = 0;
  double detect_ms = 0;              // both eyes, last cycle
  std::uint64_t frames_skipped_settling = 0;  // exposed while moving and not used
  // Of those, the frames held back after a move until the faces stood still (cameras whose
  // timing is uncertain: the image, not the settle model, says the head is at rest).
  std::uint64_t frames_still_check = 0;
  std::uint64_t frames_processed = 0;  // searched and controlled (what `frame` counts)
  // Of those, the frames exposed while the horns moved, measured against the settle model's
  // predicted angles (frame_timing.hpp); the rest were taken at rest.
  std::uint64_t frames_moving = 0;
  // Of those, the ones whose exposure the image placed within a learnt latency's window
  // (exposure_resolver.hpp).
  std::uint64_t frames_timed_by_image = 0;
  std::uint64_t frames_received = 0;   // every stereo frame, skipped ones included
  std::uint64_t frames_dropped = 0;
  std::uint64_t fixations = 0;       // geometric commands issued
  std::string last_command;          // fixate | step | ray search | sweep | jog | look | recenter
  double last_command_s = 0;         // when targets were last sent (rig clock)
  std::optional<double> match_score; // stereo patch correlation when disparity was refined
  std::optional<double> pair_likeness;  // how alike the paired boxes look (vision::faceBoxLikeness)
  std::uint64_t pairs_refused = 0;      // pairs that looked like two different faces
  rig::StereoCameraStatus cameras;
  std::array<LatencyLearningStatus, 2> latency_learning{};  // left, right
  rig::ServoControllerStatus servo_controller;  // read live, even while the loop is stuck
  std::vector<StoredLimit> stored_limits;       // the Maestro clamps these joints

  // Failures caught at the top of the loop thread: each stopped the head (servos.on_exit)
  // and the loop started again after a backoff.
  std::uint64_t loop_failures = 0;
  std::string last_loop_failure;
  double last_loop_failure_age_s = -1;  // -1: none yet
  bool restarting = false;              // stopped after a failure, waiting for the backoff
};

// The contract's /api/status document (and extensions).
nlohmann::json toJson(const LoopStatus& status);
nlohmann::json toJson(const DepthSample& sample);

}  // namespace vergence::loop
