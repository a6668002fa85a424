// The head's calibration while the server runs: the samples taken so far, what was fitted and
// when, the file it is saved in (loaded at start, refused when it was made for another image
// size or baseline), and applying it to the loop. The API's calibration routes call this.
// Thread-safe; one sample is taken at a time.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vergence/calibration/calibration_sample.hpp"
#include "vergence/calibration/known_distance_fit.hpp"
#include "vergence/calibration/sampler.hpp"
#include "vergence/config/config.hpp"
#include "vergence/geometry/head_calibration.hpp"
#include "vergence/hub/frame_hub.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::calibration {

// Another sample or procedure is running.
class Busy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A procedure's options that cannot be used (an unknown key, a value out of range): 400.
class BadProcedureOptions : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CalibrationService {
 public:
  CalibrationService(const Config& config, loop::ControlLoop& loop, rig::Rig& rig,
                     const hub::FrameHub& hub);
  ~CalibrationService();

  // Reads the calibration file, if there is one, and applies it. A file that cannot be used
  // (another image size or baseline, not readable) is left alone and the reason kept.
  void load();

  // POST /api/calibration/samples: the fixation's sample, and its pan steps stored beside it
  // (`pan_steps` of them). Throws SampleError, Busy.
  CalibrationSample addSample(const cv::Vec3d& point_mm, bool straight_ahead,
                              const SamplerOptions& options = {}, int* pan_steps = nullptr);
  // POST /api/calibration/solve: fits, applies, saves. Throws TooFewSamples.
  nlohmann::json solve(const KnownDistanceOptions& options = {});
  // DELETE /api/calibration: the configuration's nominal head again; the file is removed.
  void clear();
  // GET /api/calibration.
  nlohmann::json describe() const;

  // The procedures that take a while run one at a time on their own thread: "rotation"
  // (self-calibration by rotation), "timing" (each camera's latency) and "chessboard" (each
  // eye's intrinsics; options: folder, columns, rows, square_mm, boards, seconds). Throws Busy,
  // std::invalid_argument for an unknown procedure, BadProcedureOptions naming the option. The
  // job's state is in describe()["job"].
  nlohmann::json startProcedure(const std::string& procedure,
                                const nlohmann::json& options = nlohmann::json::object());
  // Waits for the running procedure to end (tests, tools); its result.
  nlohmann::json waitProcedure();
  static std::vector<std::string> procedures();

  geometry::HeadCalibration current() const;
  std::string filePath() const { return file_; }
  // The reason the file at start was not used, empty when it was (or there was none).
  std::string refusal() const;

  // The nominal head for these frames: the configuration's models, no calibration.
  control::ControlContext nominalContext() const;

 private:
  nlohmann::json documentLocked() const;
  void runProcedure(const std::string& procedure, const nlohmann::json& options);
  nlohmann::json rotation();
  nlohmann::json timing();
  nlohmann::json chessboard(const nlohmann::json& options);
  // The head the known-distance fit starts from: the configuration's, with each eye's camera
  // model from the chessboard when that procedure has measured it.
  control::ControlContext fitContextLocked() const;
  void progressLocked(double fraction, const std::string& what);
  void saveLocked() const;
  void applyLocked();

  Config config_;
  loop::ControlLoop& loop_;
  rig::Rig& rig_;
  std::string file_;
  int width_, height_;

  mutable std::mutex mutex_;
  std::vector<CalibrationSample> samples_;
  std::optional<KnownDistanceFit> fit_;
  geometry::HeadCalibration calibration_;
  // The latency each camera was last given from calibration_ (the timing procedure's), so that
  // only a change of it is passed on: a fit or a lens leaves the latency the loop learnt alone.
  std::array<std::optional<double>, 2> latency_given_s_{};
  std::string fitted_at_;
  std::string refusal_;
  std::atomic<bool> sampling_{false};
  const hub::FrameHub& hub_;

  // The running or last procedure (guarded by mutex_), and its thread.
  struct Job {
    std::string procedure;
    std::string state = "idle";  // idle | running | done | failed
    double progress = 0;
    std::string message;
    nlohmann::json result;
    std::string started_at, finished_at;
  } job_;
  nlohmann::json procedures_ = nlohmann::json::object();  // the last result of each, saved
  // Each eye's camera model as the chessboard measured it (none: not measured).
  std::array<std::optional<CameraCalibration>, 2> board_cameras_;
  std::jthread job_thread_;  // last: it uses everything above
};

}  // namespace vergence::calibration
