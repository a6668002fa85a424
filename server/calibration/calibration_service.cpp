// Samples, fit, file and the loop's calibration, kept together.
#include "vergence/calibration/calibration_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "vergence/calibration/calibration_json.hpp"
#include "vergence/calibration/chessboard_capture.hpp"
#include "vergence/calibration/frame_tap.hpp"
#include "vergence/calibration/rotation_check.hpp"
#include "vergence/calibration/timing_check.hpp"

namespace vergence::calibration {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFormat = 1;

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string calibrationFile(const Config& config) {
  if (!config.calibration.file.empty()) return config.calibration.file;
  return (fs::path(config.state.dir) / "calibration.json").string();
}

}  // namespace

CalibrationService::CalibrationService(const Config& config, loop::ControlLoop& loop, rig::Rig& rig,
                                       const hub::FrameHub& hub)
    : config_(config),
      loop_(loop),
      rig_(rig),
      file_(calibrationFile(config)),
      width_(rig.cameras().width()),
      height_(rig.cameras().height()),
      hub_(hub) {}

CalibrationService::~CalibrationService() {
  if (job_thread_.joinable()) job_thread_.join();
}

std::vector<std::string> CalibrationService::procedures() {
  return {"rotation", "timing", "chessboard"};
}

namespace {

// The chessboard's options, checked before the job starts so a bad one is a 400.
ChessboardCaptureOptions chessboardOptions(const json& o, std::string* folder) {
  ChessboardCaptureOptions c;
  const auto integer = [&](const char* key, int& value, int low, int high) {
    if (!o.contains(key)) return;
    const json& v = o.at(key);
    if (!v.is_number_integer() || v.get<long long>() < low || v.get<long long>() > high) {
      throw BadProcedureOptions(std::string(key) + ": must be a whole number from " +
                                std::to_string(low) + " to " + std::to_string(high));
    }
    value = v.get<int>();
  };
  const auto number = [&](const char* key, double& value, double low, double high) {
    if (!o.contains(key)) return;
    const json& v = o.at(key);
    if (!v.is_number() || !(v.get<double>() >= low && v.get<double>() <= high)) {
      throw BadProcedureOptions(std::string(key) + ": must be a number from " +
                                std::to_string(low) + " to " + std::to_string(high));
    }
    value = v.get<double>();
  };
  for (const auto& [key, value] : o.items()) {
    static const std::vector<std::string> known{"folder", "columns", "rows", "square_mm",
                                                "boards", "seconds"};
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw BadProcedureOptions("unknown option \"" + key +
                                "\" (folder, columns, rows, square_mm, boards, seconds)");
    }
  }
  integer("columns", c.pattern.columns, 3, 40);
  integer("rows", c.pattern.rows, 3, 40);
  number("square_mm", c.pattern.square_mm, 1, 500);
  integer("boards", c.boards, 5, 60);
  number("seconds", c.seconds, 5, 1800);
  if (c.pattern.columns == c.pattern.rows) {
    throw BadProcedureOptions("columns and rows: must differ (a square board's corners could be "
                              "numbered from another corner)");
  }
  if (o.contains("folder")) {
    if (!o.at("folder").is_string() || o.at("folder").get<std::string>().empty()) {
      throw BadProcedureOptions("folder: must be a folder's path");
    }
    *folder = o.at("folder").get<std::string>();
  }
  return c;
}

}  // namespace

json CalibrationService::startProcedure(const std::string& procedure, const json& options) {
  const auto names = procedures();
  if (std::find(names.begin(), names.end(), procedure) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown procedure \"" + procedure + "\" (" + list + ")");
  }
  if (!options.is_object()) throw BadProcedureOptions("the options must be a JSON object");
  if (procedure == "chessboard") {
    std::string folder;
    chessboardOptions(options, &folder);
  } else if (!options.empty()) {
    throw BadProcedureOptions("unknown option \"" + options.items().begin().key() + "\": " +
                              procedure + " takes none");
  }
  if (sampling_.exchange(true)) throw Busy("a calibration sample or procedure is running already");
  std::lock_guard lock(mutex_);
  if (job_thread_.joinable()) job_thread_.join();
  job_ = Job{procedure, "running", 0, "starting", nullptr, utcNow(), ""};
  job_thread_ = std::jthread([this, procedure, options] { runProcedure(procedure, options); });
  return {{"procedure", procedure}, {"state", "running"}, {"started_at", job_.started_at}};
}

json CalibrationService::waitProcedure() {
  std::jthread thread;
  {
    std::lock_guard lock(mutex_);
    thread = std::move(job_thread_);
  }
  if (thread.joinable()) thread.join();
  std::lock_guard lock(mutex_);
  return {{"procedure", job_.procedure}, {"state", job_.state}, {"message", job_.message},
          {"result", job_.result}};
}

void CalibrationService::runProcedure(const std::string& procedure, const json& options) {
  json result;
  std::string state = "done", message = "done";
  try {
    if (procedure == "rotation") result = rotation();
    if (procedure == "timing") result = timing();
    if (procedure == "chessboard") result = chessboard(options);
  } catch (const std::exception& e) {
    state = "failed";
    message = e.what();
  }
  {
    std::lock_guard lock(mutex_);
    job_.state = state;
    job_.message = message;
    job_.progress = 1;
    job_.result = result;
    job_.finished_at = utcNow();
    if (state == "done") {
      procedures_[procedure] = result;
      procedures_[procedure]["measured_at"] = job_.finished_at;
      try {
        saveLocked();
      } catch (const std::exception& e) {
        job_.message = std::string("measured, but not saved: ") + e.what();
      }
    }
  }
  sampling_ = false;
}

json CalibrationService::rotation() {
  FrameTap tap(loop_, hub_);
  const RotationMeasurements m = measureRotation(tap, {}, [this](double fraction, const std::string& what) {
    std::lock_guard lock(mutex_);
    job_.progress = fraction;
    job_.message = what;
  });
  control::ControlContext context = nominalContext();
  {
    // The scales when the known distances gave them, the lenses when the chessboard did.
    std::lock_guard lock(mutex_);
    context = control::ControlContext::fromConfig(config_, width_, height_, calibration_);
  }
  const RotationReport report = analyseRotation(m, context);
  json j = toJson(m, report);
  j["scales_from"] = fit_ ? "the known-distance fit" : "nominal (fit the known distances for a true fx)";
  return j;
}

json CalibrationService::timing() {
  FrameTap tap(loop_, hub_);
  // What each camera applies now: the measured error is on top of it.
  const rig::StereoCameraStatus cameras = rig_.cameras().status();
  const std::array<double, 2> applied{cameras.left.latency_s.value_or(0.0),
                                      cameras.right.latency_s.value_or(0.0)};
  TimingOptions options;
  options.pulse_up_sign = {config_.servos.joint(Joint::Left).direction,
                           config_.servos.joint(Joint::Right).direction};
  const std::array<EyeTiming, 2> timing =
      measureTiming(tap, applied, options, [this](double fraction, const std::string& what) {
        std::lock_guard lock(mutex_);
        job_.progress = fraction;
        job_.message = what;
      });
  json j = toJson(timing);
  // Applied where the trials agree. A camera's latency is what the loop subtracts from a
  // frame's stamp to know when it was exposed, and too small a value is the dangerous side (a
  // frame taken while the servos still moved would pass for one taken after): unless the
  // trials pin it to within kTightS, the upper end of what they allow is applied.
  constexpr double kTightS = 0.010;
  bool any = false;
  {
    std::lock_guard lock(mutex_);
    for (int eye = 0; eye < 2; ++eye) {
      const EyeTiming& t = timing[eye];
      json& out = j[eye == 0 ? "left" : "right"];
      const int seen = static_cast<int>(t.trials.size());
      if (!t.latency_s || seen < (options.trials + 1) / 2) {
        out["applied_ms"] = nullptr;
        out["why_not"] = "only " + std::to_string(seen) + " of " + std::to_string(options.trials) +
                         " trials saw the step";
        continue;
      }
      const double latency =
          t.uncertainty_s <= kTightS ? *t.latency_s : *t.latency_s + t.uncertainty_s;
      calibration_.latency_s[eye] = latency;
      out["applied_ms"] = 1000 * latency;
      any = true;
    }
    if (any) applyLocked();
  }
  j["applied"] = any;
  return j;
}

control::ControlContext CalibrationService::nominalContext() const {
  return control::ControlContext::fromConfig(config_, width_, height_);
}

control::ControlContext CalibrationService::fitContextLocked() const {
  geometry::HeadCalibration lenses;
  lenses.cameras = board_cameras_;
  return control::ControlContext::fromConfig(config_, width_, height_, lenses);
}

void CalibrationService::progressLocked(double fraction, const std::string& what) {
  job_.progress = fraction;
  job_.message = what;
}

json CalibrationService::chessboard(const json& options) {
  std::string folder;
  const ChessboardCaptureOptions capture = chessboardOptions(options, &folder);
  const Progress progress = [this](double fraction, const std::string& what) {
    std::lock_guard lock(mutex_);
    progressLocked(fraction, what);
  };
  FrameTap tap(loop_, hub_);
  ChessboardViews views;
  std::string source;
  if (!folder.empty()) {
    views = readBoardPhotos(folder);
    source = "photos in " + folder;
  } else if (rig::SimulationControl* simulation = rig_.simulation()) {
    views = captureSimulatedBoards(tap, *simulation, config_.rig.baseline_mm, capture, progress);
    source = "the simulated board";
  } else {
    views = captureHeldBoards(tap, capture, progress);
    source = "a board held before the cameras";
  }
  progress(0.92, "fitting each eye's lens");
  json result = {{"source", source},
                 {"pattern", {{"columns", capture.pattern.columns},
                              {"rows", capture.pattern.rows},
                              {"square_mm", capture.pattern.square_mm}}}};
  std::array<std::optional<CameraCalibration>, 2> measured;
  std::string failures;
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    json views_json = json::array();
    try {
      const ChessboardIntrinsics fit = calibrateFromChessboards(views[e], capture.pattern);
      if (fit.image_size.width != width_ || fit.image_size.height != height_) {
        throw ChessboardError("the photos are " + std::to_string(fit.image_size.width) + "x" +
                                  std::to_string(fit.image_size.height) + ", the cameras " +
                                  std::to_string(width_) + "x" + std::to_string(height_),
                              fit.views);
      }
      for (const ChessboardView& v : fit.views) {
        views_json.push_back({{"name", v.name}, {"used", v.used}, {"reason", v.reason},
                              {"rms_px", v.rms_px}});
      }
      measured[e] = fit.camera;
      const auto& d = fit.deviation;
      result[eye] = {{"fx", fit.camera.fx}, {"fy", fit.camera.fy}, {"cx", fit.camera.cx},
                     {"cy", fit.camera.cy}, {"k1", fit.camera.distortion.at(0)},
                     {"k2", fit.camera.distortion.at(1)},
                     {"sigma", {{"fx", d.fx}, {"fy", d.fy}, {"cx", d.cx}, {"cy", d.cy},
                                {"k1", d.k1}, {"k2", d.k2}}},
                     {"rms_px", fit.rms_px}, {"boards_used", fit.boards_used},
                     {"views", views_json}};
    } catch (const ChessboardError& e) {
      for (const ChessboardView& v : e.views()) {
        views_json.push_back({{"name", v.name}, {"used", v.used}, {"reason", v.reason}});
      }
      result[eye] = {{"error", e.what()}, {"views", views_json}};
      failures += std::string(failures.empty() ? "" : "; ") + eye + " eye: " + e.what();
    }
  }
  if (!measured[0] && !measured[1]) throw std::runtime_error(failures);
  std::lock_guard lock(mutex_);
  for (int e = 0; e < 2; ++e) {
    if (measured[e]) board_cameras_[e] = measured[e];
  }
  geometry::HeadCalibration lenses;
  lenses.cameras = board_cameras_;
  result["head"] = toJson(lenses);
  // The known distances were seen through the old lenses: fit them again through the new ones
  // (the boresights move with the principal points).
  if (fit_) {
    try {
      KnownDistanceFit fit = fitKnownDistances(fitContextLocked(), samples_);
      const geometry::HeadCalibration previous = calibration_;
      calibration_ = fit.calibration;
      calibration_.latency_s = previous.latency_s;
      fit_ = std::move(fit);
      fitted_at_ = utcNow();
      result["refitted"] = true;
    } catch (const std::exception& e) {
      result["refitted"] = std::string("not refitted: ") + e.what();
    }
  } else {
    for (int e = 0; e < 2; ++e) {
      if (board_cameras_[e]) calibration_.cameras[e] = board_cameras_[e];
    }
    result["refitted"] = false;
  }
  if (!failures.empty()) result["warning"] = failures;
  applyLocked();
  return result;
}

void CalibrationService::load() {
  std::lock_guard lock(mutex_);
  std::error_code ec;
  if (!fs::exists(file_, ec)) return;
  try {
    std::ifstream in(file_);
    if (!in) throw std::runtime_error("cannot be read");
    const json document = json::parse(in);
    if (document.value("format", 0) != kFormat) {
      throw std::runtime_error("format " + std::to_string(document.value("format", 0)) +
                               " is not " + std::to_string(kFormat));
    }
    const json& made = document.at("made_for");
    const int w = made.at("width").get<int>(), h = made.at("height").get<int>();
    const double b = made.at("baseline_mm").get<double>();
    if (w != width_ || h != height_ || std::abs(b - config_.rig.baseline_mm) > 1e-6) {
      throw std::runtime_error("it was made for " + std::to_string(w) + "x" + std::to_string(h) +
                               " frames and a " + json(b).dump() + " mm baseline; this head has " +
                               std::to_string(width_) + "x" + std::to_string(height_) + " and " +
                               json(config_.rig.baseline_mm).dump() +
                               " mm: calibrate again (DELETE /api/calibration, then new samples)");
    }
    std::vector<CalibrationSample> samples;
    for (const json& s : document.value("samples", json::array())) samples.push_back(sampleFromJson(s));
    calibration_ = headCalibrationFromJson(document.at("calibration"));
    procedures_ = document.value("procedures", json::object());
    board_cameras_ = {};
    if (procedures_.contains("chessboard") && procedures_["chessboard"].contains("head")) {
      board_cameras_ = headCalibrationFromJson(procedures_["chessboard"]["head"]).cameras;
    }
    samples_ = std::move(samples);
    fitted_at_ = document.value("fitted_at", std::string());
    if (!samples_.empty() && distinctDistances(samples_) >= 2) {
      try {
        fit_ = fitKnownDistances(fitContextLocked(), samples_);
      } catch (const std::exception&) {
        fit_.reset();
      }
    }
    applyLocked();
    std::cerr << "vergence-server: calibration from " << file_ << " (fitted " << fitted_at_ << ")\n";
  } catch (const std::exception& e) {
    refusal_ = file_ + ": not used: " + e.what();
    std::cerr << "vergence-server: " << refusal_ << "\n";
  }
}

CalibrationSample CalibrationService::addSample(const cv::Vec3d& point_mm, bool straight_ahead,
                                                const SamplerOptions& options, int* pan_steps) {
  if (sampling_.exchange(true)) throw Busy("a calibration sample or procedure is running already");
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag = false; }
  } release{sampling_};
  const auto started = std::chrono::steady_clock::now();
  CalibrationSample sample = takeSample(loop_, point_mm, straight_ahead, options);
  // The steps need the fixation's face point held; a step that fails loses only itself.
  std::vector<CalibrationSample> steps;
  try {
    steps = takePanSteps(loop_, nominalContext(), sample, options, {},
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  } catch (const SampleError&) {
    steps.clear();
  }
  std::lock_guard lock(mutex_);
  int group = 0;
  for (const auto& s : samples_) group = std::max(group, s.group + 1);
  // With steps, the first is the fixation again with the neck from below like the others: it
  // replaces the automatic one, whose neck may rest a deadband to either side.
  if (!steps.empty() && steps.front().pan_step_deg == 0) {
    sample = steps.front();
    steps.erase(steps.begin());
  }
  sample.group = group;
  samples_.push_back(sample);
  for (CalibrationSample& s : steps) {
    s.group = group;
    samples_.push_back(s);
  }
  if (pan_steps) *pan_steps = static_cast<int>(steps.size());
  return sample;
}

json CalibrationService::solve(const KnownDistanceOptions& options) {
  std::lock_guard lock(mutex_);
  KnownDistanceFit fit = fitKnownDistances(fitContextLocked(), samples_, options);
  // The procedures' other results (latency, chessboard intrinsics) stay; the fit brings the
  // joints, the eyes' vertical alignment and (when asked) the optical centre.
  const geometry::HeadCalibration previous = calibration_;
  calibration_ = fit.calibration;
  calibration_.latency_s = previous.latency_s;
  fit_ = std::move(fit);
  fitted_at_ = utcNow();
  applyLocked();
  saveLocked();
  json answer = toJson(*fit_);
  answer["calibration"] = toJson(calibration_);
  answer["fitted_at"] = fitted_at_;
  answer["file"] = file_;
  return answer;
}

void CalibrationService::clear() {
  std::lock_guard lock(mutex_);
  samples_.clear();
  procedures_ = json::object();
  board_cameras_ = {};
  fit_.reset();
  calibration_ = {};
  fitted_at_.clear();
  refusal_.clear();
  applyLocked();
  std::error_code ec;
  fs::remove(file_, ec);
}

geometry::HeadCalibration CalibrationService::current() const {
  std::lock_guard lock(mutex_);
  return calibration_;
}

std::string CalibrationService::refusal() const {
  std::lock_guard lock(mutex_);
  return refusal_;
}

void CalibrationService::applyLocked() {
  loop_.setCalibration(calibration_);
  // A measured latency replaces the configured one; clearing it brings that back. Only a
  // change is passed on: set on every apply, a fit of the known distances wiped the latency
  // the loop had learnt from its moves (none of it from this calibration), the camera's frames
  // went back to an unknown third of a second, and pursuit after the contract's calibration
  // used no frame taken while moving (41 px RMS on the 100 mm/s figure-eight against 2.5).
  for (int eye = 0; eye < 2; ++eye) {
    if (calibration_.latency_s[eye] == latency_given_s_[eye]) continue;
    rig_.cameras().setLatencyS(eye, calibration_.latency_s[eye]);
    latency_given_s_[eye] = calibration_.latency_s[eye];
  }
}

json CalibrationService::documentLocked() const {
  json samples = json::array();
  for (const auto& s : samples_) samples.push_back(toJson(s));
  return {{"format", kFormat},
          {"made_for", {{"width", width_}, {"height", height_}, {"baseline_mm", config_.rig.baseline_mm}}},
          {"fitted_at", fitted_at_},
          {"calibration", toJson(calibration_)},
          {"samples", samples},
          {"procedures", procedures_}};
}

void CalibrationService::saveLocked() const {
  const fs::path path(file_);
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  // Written beside and renamed over, so a crash never leaves half a file.
  const std::string temporary = file_ + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) throw std::runtime_error(file_ + ": cannot be written");
    out << documentLocked().dump(2, ' ', false, json::error_handler_t::replace) << "\n";
    if (!out) throw std::runtime_error(file_ + ": cannot be written");
  }
  fs::rename(temporary, path, ec);
  if (ec) throw std::runtime_error(file_ + ": cannot be written: " + ec.message());
}

json CalibrationService::describe() const {
  std::lock_guard lock(mutex_);
  json d = documentLocked();
  d.erase("format");
  d["state"] = fitted_at_.empty() ? "nominal" : "fitted";
  d["file"] = file_;
  d["refused"] = refusal_.empty() ? json(nullptr) : json(refusal_);
  d["fit"] = fit_ ? toJson(*fit_) : json(nullptr);
  d["sampling"] = sampling_.load();
  d["distances"] = distinctDistances(samples_);
  d["job"] = {{"procedure", job_.procedure}, {"state", job_.state}, {"progress", job_.progress},
              {"message", job_.message}, {"started_at", job_.started_at},
              {"finished_at", job_.finished_at}, {"result", job_.result}};
  return d;
}

}  // namespace vergence::calibration
