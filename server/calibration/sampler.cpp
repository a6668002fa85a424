// Waiting for a converged fixation and averaging the face point over frames at rest.
#include "vergence/calibration/sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <vector>

#include "vergence/geometry/vergence_step.hpp"

namespace vergence::calibration {

namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::uint64_t movesOf(const loop::LoopStatus& s) {
  std::uint64_t moves = 0;
  for (const auto& j : s.servos) moves += j.moves;
  return moves;
}

rig::JointPositions targetsOf(const loop::LoopStatus& s) {
  rig::JointPositions p{};
  for (int i = 0; i < 4; ++i) p[i] = s.servos[i].position_qus;
  return p;
}

// Mean of one eye's points and their spread (per axis, pooled).
void meanAndSpread(const std::vector<std::array<cv::Point2d, 2>>& points, int eye, cv::Point2d& mean,
                   double& spread) {
  mean = {0, 0};
  for (const auto& p : points) mean += p[eye];
  mean /= static_cast<double>(points.size());
  double var = 0;
  for (const auto& p : points) {
    var += (p[eye].x - mean.x) * (p[eye].x - mean.x) + (p[eye].y - mean.y) * (p[eye].y - mean.y);
  }
  spread = std::sqrt(var / (2.0 * static_cast<double>(points.size())));
}

}  // namespace

namespace {

cv::Point2d boxCentre(const loop::FaceBox& f) {
  return {f.box.x + f.box.width / 2.0, f.box.y + f.box.height / 2.0};
}

// Watches the loop until both eyes hold the face with the servos unchanged (and converged,
// when asked) for `settled_frames`, then averages `average_frames` such frames. Throws
// SampleError: 409 without a face or in manual mode (unless `manual_ok`), 504 after the timeout.
CalibrationSample averageAtRest(loop::ControlLoop& loop, const SamplerOptions& options,
                                bool require_converged, bool manual_ok, const SampleProgress& progress) {
  loop::LoopStatus status = loop.status();
  const double fps = std::max(1.0, status.loop_hz > 0 ? status.loop_hz : 30.0);
  // Frames are the clock here: the loop's own time (real or stepped) passes with them.
  const auto frames_for = [&](double seconds) { return std::max(1, static_cast<int>(std::ceil(seconds * fps))); };
  const int give_up = frames_for(options.timeout_s);
  const int no_face_limit = frames_for(options.no_face_s);
  const auto started = std::chrono::steady_clock::now();

  int frames = 0, no_face = 0, stable = 0;
  bool seen_face = false;
  std::vector<std::array<cv::Point2d, 2>> collected, boxes;
  rig::JointPositions last_targets = targetsOf(status);
  std::uint64_t last_moves = movesOf(status);
  rig::JointPositions last_held{};  // the targets of the run being collected
  // The longest still run cut short so far, with the targets it was held at.
  struct Run {
    std::vector<std::array<cv::Point2d, 2>> centres, boxes;
    rig::JointPositions targets{};
  } longest;
  const auto sampleOf = [](const std::vector<std::array<cv::Point2d, 2>>& centres,
                           const std::vector<std::array<cv::Point2d, 2>>& box_centres,
                           const rig::JointPositions& held) {
    CalibrationSample sample;
    sample.targets = held;
    sample.frames = static_cast<int>(centres.size());
    sample.recorded_at = utcNow();
    for (int e = 0; e < 2; ++e) {
      meanAndSpread(centres, e, sample.centres[e], sample.spread_px[e]);
      meanAndSpread(box_centres, e, sample.box_centres[e], sample.box_spread_px[e]);
    }
    return sample;
  };
  const int enough_at_the_end = std::min(options.min_average_frames, options.average_frames);
  while (true) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (frames >= give_up || (loop.running() && elapsed > options.timeout_s)) {
      if (collected.size() > longest.centres.size()) longest = {collected, boxes, last_held};
      if (static_cast<int>(longest.centres.size()) >= enough_at_the_end) {
        return sampleOf(longest.centres, longest.boxes, longest.targets);
      }
      throw SampleError(504, "not converged",
                        "the head did not settle on the face within " +
                            std::to_string(static_cast<int>(options.timeout_s)) + " s" +
                            (seen_face ? "" : " (no face seen)"));
    }
    const auto next = loop.nextStatus(status.frame, 1.0);
    if (!next) continue;  // no frame: the cameras are down; the timeout decides
    status = *next;
    ++frames;
    if (status.mode == "manual" && !manual_ok) {
      throw SampleError(409, "manual mode", "the head was switched to manual mode while sampling");
    }
    const bool both = status.faces[0] && status.faces[1];
    if (!status.faces[0] && !status.faces[1]) {
      if (++no_face >= no_face_limit && !seen_face) {
        throw SampleError(409, "no face", "no face in view of either eye for " +
                                              std::to_string(options.no_face_s) + " s");
      }
    } else {
      no_face = 0;
      seen_face = true;
    }
    const rig::JointPositions targets = targetsOf(status);
    const std::uint64_t moves = movesOf(status);
    const bool still = targets == last_targets && moves == last_moves;
    last_targets = targets;
    last_moves = moves;
    if (!(both && (status.converged || !require_converged) && still && !status.settling)) {
      if (collected.size() > longest.centres.size()) longest = {collected, boxes, last_held};
      stable = 0;
      collected.clear();
      boxes.clear();
      continue;
    }
    if (++stable <= options.settled_frames) continue;
    last_held = targets;
    collected.push_back({status.faces[0]->centre, status.faces[1]->centre});
    boxes.push_back({boxCentre(*status.faces[0]), boxCentre(*status.faces[1])});
    if (progress) progress("averaging frame " + std::to_string(collected.size()) + " of " +
                           std::to_string(options.average_frames));
    if (static_cast<int>(collected.size()) < options.average_frames) continue;
    return sampleOf(collected, boxes, targets);
  }
}

// Waits until the loop has taken the last command and the head rests again (any face): one
// frame's look at where the face is then.
CalibrationSample glanceAtRest(loop::ControlLoop& loop, const SamplerOptions& options) {
  return averageAtRest(loop, {options.timeout_s, options.no_face_s, 1, 1}, false, true, {});
}

// How far the neck has turned from the fixation, and the eyes back against it: what undoes
// the steps, one cut short included.
struct Turned {
  double neck_deg = 0;
  double eyes_deg = 0;
};

using Deadline = std::chrono::steady_clock::time_point;

// What is left until the deadline, for one wait of a step: each of its waits has only that.
SamplerOptions within(const SamplerOptions& options, Deadline deadline) {
  SamplerOptions left = options;
  const double seconds = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
  left.timeout_s = std::clamp(seconds, 0.5, options.timeout_s);
  return left;
}

// In manual mode: the neck turned by `pan_deg`, arriving from below as the eyes always do, with
// the eyes turned back as much, then the eyes brought onto the held face point by its pixel
// offsets (nominal camera: a step or two is enough, and the sample does not need it centred,
// only seen well). From below because a horn stops up to half its deadband short of the pulse,
// on the side it came from: a neck that came down to one step and up to the other turns 16 qus
// (0.36 deg) less between them than commanded, which the fit read as a neck scale 6 % low.
CalibrationSample panStep(loop::ControlLoop& loop, const control::ControlContext& nominal,
                          double pan_deg, const SamplerOptions& options, Deadline deadline,
                          Turned& turned) {
  const JointConfig& pan = nominal.servos.joint(Joint::Pan);
  // Below by twice the configured deadband and more, as the planner's vias: a real one may be larger.
  const double below_deg = (2 * std::ceil(pan.deadband_qus) + 2) / pan.qus_per_degree;
  loop.jog(Joint::Pan, pan_deg - below_deg);
  turned.neck_deg += pan_deg - below_deg;
  glanceAtRest(loop, within(options, deadline));
  loop.jog(Joint::Pan, below_deg);
  turned.neck_deg += below_deg;
  loop.jog(Joint::Left, -pan_deg);
  loop.jog(Joint::Right, pan_deg);
  turned.eyes_deg += pan_deg;
  CalibrationSample at = glanceAtRest(loop, within(options, deadline));
  for (int refine = 0; refine < 2; ++refine) {
    double worst = 0;
    for (int e = 0; e < 2; ++e) {
      const auto eye = static_cast<geometry::Eye>(e);
      worst = std::max(worst, std::abs(at.centres[e].x - nominal.camera(eye).cx()));
      loop.jog(e == 0 ? Joint::Left : Joint::Right,
               geometry::vergenceCorrectionDeg(nominal.camera(eye), eye, at.centres[e]));
    }
    if (worst < 1.5) break;
    at = glanceAtRest(loop, within(options, deadline));
  }
  return averageAtRest(loop, within(options, deadline), false, true, {});
}

}  // namespace

CalibrationSample takeSample(loop::ControlLoop& loop, const cv::Vec3d& point_mm, bool straight_ahead,
                             const SamplerOptions& options, const SampleProgress& progress) {
  if (loop.status().mode == "manual") {
    throw SampleError(409, "manual mode",
                      "a calibration sample needs an automatic mode, which fixates the face; "
                      "PUT /api/mode {\"mode\": \"geometric\"} first");
  }
  // An on-command geometric head fixates when asked; the others fixate by themselves.
  loop.fixate();
  CalibrationSample sample = averageAtRest(loop, options, true, false, progress);
  sample.point_mm = point_mm;
  sample.straight_ahead = straight_ahead;
  return sample;
}

std::vector<CalibrationSample> takePanSteps(loop::ControlLoop& loop, const control::ControlContext& nominal,
                                            const CalibrationSample& main, const SamplerOptions& options,
                                            const SampleProgress& progress, double spent_s) {
  std::vector<CalibrationSample> steps;
  if (options.pan_step_deg <= 0) return steps;
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return spent_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  const std::string mode = loop.status().mode;
  loop.setMode("manual");
  Turned turned;
  try {
    // The fixation again, its neck now from below too (where the automatic mode left the neck,
    // it may rest a deadband away), then a step either way.
    double longest_s = 0;  // the longest step so far: what the next one may take
    for (double step : {0.0, options.pan_step_deg, -options.pan_step_deg}) {
      // Stay inside the neck's range; a step that would leave it is left out.
      const double pan = nominal.angleOf(Joint::Pan, main.targets[static_cast<int>(Joint::Pan)]) + step;
      const geometry::AngleRange range = nominal.range(Joint::Pan);
      if (pan < range.low_deg || pan > range.high_deg) continue;
      // The fixation again alone would tell nothing new: without time for a step after it,
      // none is taken.
      const double needed_s = step == 0 ? 2 * std::max(longest_s, 3.0) : std::max(longest_s, 3.0);
      if (elapsed() + needed_s > options.budget_s) break;
      if (progress) progress(step == 0 ? std::string("the fixation, neck from below")
                                       : "pan step " + std::to_string(static_cast<int>(step)) + " deg");
      const double before_s = elapsed();
      SamplerOptions at = options;
      if (step != 0) at.average_frames = std::min(options.average_frames, options.pan_step_frames);
      // A step has only what is left of the budget, all its waits together: each of them
      // once had the whole 20 s, and a head slow to settle (a camera of unknown latency) made
      // a sample answer after 50 s where the client was promised about 20. A step cut short
      // is left out; those before it stay.
      const Deadline deadline =
          std::chrono::steady_clock::now() +
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(std::max(0.0, options.budget_s - elapsed())));
      CalibrationSample s;
      try {
        s = panStep(loop, nominal, step - turned.neck_deg, at, deadline, turned);
      } catch (const SampleError& e) {
        if (e.status() != 504) throw;
        break;
      }
      longest_s = std::max(longest_s, elapsed() - before_s);
      s.point_mm = main.point_mm;
      s.straight_ahead = main.straight_ahead && step == 0;
      s.pan_step_deg = step;
      steps.push_back(s);
    }
    // Back where the fixation was (the automatic mode takes it from there).
    loop.jog(Joint::Pan, -turned.neck_deg);
    loop.jog(Joint::Left, turned.eyes_deg);
    loop.jog(Joint::Right, -turned.eyes_deg);
  } catch (...) {
    loop.jog(Joint::Pan, -turned.neck_deg);
    loop.jog(Joint::Left, turned.eyes_deg);
    loop.jog(Joint::Right, -turned.eyes_deg);
    loop.setMode(mode);
    throw;
  }
  loop.setMode(mode);
  // The fixation again with no step after it tells nothing the first did not.
  if (steps.size() == 1) steps.clear();
  return steps;
}

}  // namespace vergence::calibration
