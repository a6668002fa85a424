// Stepping each joint and reading what the images did.
#include "vergence/calibration/rotation_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace vergence::calibration {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kStillPx = 0.3;   // consecutive frames closer than this: the image is at rest
constexpr int kStillFrames = 3;

const char* eyeName(int e) { return e == 0 ? "left" : "right"; }

std::string jointPath(Joint j) { return std::string("servos.joints.") + jointName(j); }

std::array<cv::Mat, 2> greys(const hub::HubFrame& frame) {
  return {correlationImage(frame.frame().left.image), correlationImage(frame.frame().right.image)};
}

std::array<cv::Mat, 2> nextGreys(FrameTap& tap) {
  const auto frame = tap.next();
  if (!frame) throw std::runtime_error("the cameras gave no frame for a second");
  return greys(*frame);
}

// From `now` on, the images once they are at rest (kStillFrames consecutive frames that do
// not move), or as they are after `budget` frames.
std::array<cv::Mat, 2> atRest(FrameTap& tap, std::array<cv::Mat, 2> now, int budget) {
  int still = 0;
  for (int i = 0; i < budget && still < kStillFrames; ++i) {
    std::array<cv::Mat, 2> next = nextGreys(tap);
    const double step = std::max(cv::norm(measureShiftPrepared(now[0], next[0]).shift),
                                 cv::norm(measureShiftPrepared(now[1], next[1]).shift));
    still = step < kStillPx ? still + 1 : 0;
    now = std::move(next);
  }
  return now;
}

// Waits until the images differ from `reference` by more than `threshold` px (the move has
// reached the cameras, whatever their latency), then until they are at rest; the resting
// images. With no movement within the wait, the images as they are (the joint did not move).
std::array<cv::Mat, 2> afterMove(FrameTap& tap, const std::array<cv::Mat, 2>& reference,
                                 double threshold, int budget) {
  std::array<cv::Mat, 2> now = reference;
  for (int i = 0; i < budget; ++i) {
    now = nextGreys(tap);
    const double moved = std::max(cv::norm(measureShiftPrepared(reference[0], now[0]).shift),
                                  cv::norm(measureShiftPrepared(reference[1], now[1]).shift));
    if (moved > threshold) break;
  }
  return atRest(tap, now, budget);
}

}  // namespace

RotationMeasurements measureRotation(FrameTap& tap, const RotationOptions& options,
                                     const Progress& progress) {
  loop::ControlLoop& loop = tap.loop();
  const std::string mode = loop.status().mode;
  loop.setMode("manual");
  loop.recenter();
  RotationMeasurements m;
  // Frames are the clock: the loop's time passes with them, stepped or real.
  const int budget = std::max(5, static_cast<int>(options.wait_s * 30));
  try {
    std::array<cv::Mat, 2> reference = atRest(tap, nextGreys(tap), budget);
    m.stereo = measureShiftPrepared(reference[0], reference[1]);
    const std::array<std::pair<Joint, double>, 4> plan{{{Joint::Pan, options.pan_step_deg},
                                                        {Joint::Tilt, options.tilt_step_deg},
                                                        {Joint::Left, options.eye_step_deg},
                                                        {Joint::Right, options.eye_step_deg}}};
    for (std::size_t k = 0; k < plan.size(); ++k) {
      const auto [joint, step] = plan[k];
      if (progress) progress(k / 4.0, std::string("stepping ") + jointName(joint));
      JointStep s{joint, step, {}, {}};
      loop.jog(joint, step);
      const std::array<cv::Mat, 2> moved = afterMove(tap, reference, 2.0, budget);
      for (int e = 0; e < 2; ++e) s.shift[e] = measureShiftPrepared(reference[e], moved[e]);
      loop.jog(joint, -step);
      const std::array<cv::Mat, 2> back = afterMove(tap, moved, 2.0, budget);
      for (int e = 0; e < 2; ++e) s.back[e] = measureShiftPrepared(moved[e], back[e]);
      reference = back;
      m.steps.push_back(s);
    }
  } catch (...) {
    loop.setMode(mode);
    throw;
  }
  loop.setMode(mode);
  if (progress) progress(1.0, "done");
  return m;
}

RotationReport analyseRotation(const RotationMeasurements& m, const control::ControlContext& c) {
  RotationReport r;
  bool crossed[2] = {false, false};
  for (const JointStep& s : m.steps) {
    const int direction = c.servos.joint(s.joint).direction;
    const int channel = c.servos.joint(s.joint).channel;
    // What a correctly wired head shows for +step: in pixels, by eye.
    const double expected = c.camera(geometry::Eye::Left).fx() * std::tan(s.step_deg * kDeg);
    const double threshold = std::max(2.0, 0.25 * expected);
    std::array<bool, 2> moved{}, horizontal{};
    for (int e = 0; e < 2; ++e) {
      const cv::Point2d d = s.shift[e].shift;
      moved[e] = cv::norm(d) > threshold;
      horizontal[e] = std::abs(d.x) >= std::abs(d.y);
    }
    std::ostringstream what;
    what << "jogging " << jointName(s.joint) << " (channel " << channel << ") by +" << s.step_deg << " deg ";
    if (!moved[0] && !moved[1]) {
      r.faults.push_back(what.str() + "moved neither image: is that servo powered, and on channel " +
                         std::to_string(channel) + "?");
      continue;
    }
    if (s.joint == Joint::Pan || s.joint == Joint::Tilt) {
      const bool want_horizontal = s.joint == Joint::Pan;
      if (moved[0] && moved[1] && horizontal[0] != want_horizontal && horizontal[1] != want_horizontal) {
        r.faults.push_back(what.str() + "moved both images " + (want_horizontal ? "up or down" : "sideways") +
                           ": pan and tilt are on each other's channels; exchange " + jointPath(Joint::Pan) +
                           ".channel and " + jointPath(Joint::Tilt) + ".channel");
        continue;
      }
      if (moved[0] != moved[1]) {
        r.faults.push_back(what.str() + "moved only the " + eyeName(moved[0] ? 0 : 1) +
                           " image: that channel drives an eye, not the neck; check the channels of " +
                           jointPath(s.joint) + " and of the " + eyeName(moved[0] ? 0 : 1) + " eye");
        continue;
      }
      // Pan right moves the room left in both images; tilt up moves it down.
      const double seen = want_horizontal ? s.shift[0].shift.x + s.shift[1].shift.x
                                          : s.shift[0].shift.y + s.shift[1].shift.y;
      const bool right_way = want_horizontal ? seen < 0 : seen > 0;
      if (!right_way) {
        r.faults.push_back(what.str() + "moved the images " +
                           (want_horizontal ? "right instead of left" : "up instead of down") +
                           ": the joint turns the wrong way round; set " + jointPath(s.joint) +
                           ".direction to " + std::to_string(-direction));
      }
      continue;
    }
    // An eye: its own image moves sideways, the other stays.
    const int own = s.joint == Joint::Left ? 0 : 1, other = 1 - own;
    if (moved[other] && !moved[own]) {
      crossed[own] = true;
      continue;  // reported below, once both eyes are known
    }
    if (moved[own] && moved[other]) {
      r.faults.push_back(what.str() + "moved both images: that channel drives the neck, not the " +
                         eyeName(own) + " eye; check " + jointPath(s.joint) + ".channel");
      continue;
    }
    if (!horizontal[own]) {
      r.faults.push_back(what.str() + "moved the " + eyeName(own) +
                         " image up or down: that channel drives the tilt; check " + jointPath(s.joint) +
                         ".channel and " + jointPath(Joint::Tilt) + ".channel");
      continue;
    }
    // Inward: the left eye turns right (the room goes left), the right eye turns left.
    const double dx = s.shift[own].shift.x;
    const bool right_way = own == 0 ? dx < 0 : dx > 0;
    if (!right_way) {
      r.faults.push_back(what.str() + "turned the " + eyeName(own) + " eye outward (its image moved " +
                         (dx > 0 ? "right" : "left") + "): the joint is wired the wrong way round; set " +
                         jointPath(s.joint) + ".direction to " + std::to_string(-direction));
    }
    r.px_per_deg[own] = std::abs(dx) / s.step_deg;
    const double physical = s.step_deg * std::abs(c.calibration(s.joint).scale);
    r.fx[own] = std::abs(dx) / std::tan(physical * kDeg);
  }
  if (crossed[0] || crossed[1]) {
    // Crossed both ways: either the cameras or the eyes' channels are exchanged. With the eyes
    // parallel, a room seen by a correctly placed pair shows further left in the right image.
    const bool cameras_swapped = m.stereo.response > 0.05 && m.stereo.shift.x > 1.0;
    std::string fault = "turning the left eye moved the right image";
    if (crossed[0] && crossed[1]) fault += ", and turning the right eye the left image";
    fault += cameras_swapped
                 ? ": the cameras are swapped (the left image sees from the right of the other); "
                   "exchange cameras.left and cameras.right"
                 : ": the eyes' servos are on each other's channels; exchange " + jointPath(Joint::Left) +
                       ".channel and " + jointPath(Joint::Right) + ".channel (or, if the cameras are "
                       "swapped, cameras.left and cameras.right)";
    r.faults.push_back(fault);
  }
  return r;
}

nlohmann::json toJson(const RotationMeasurements& m, const RotationReport& r) {
  nlohmann::json steps = nlohmann::json::array();
  const auto shift = [](const ImageShift& s) {
    return nlohmann::json{{"x", s.shift.x}, {"y", s.shift.y}, {"response", s.response}};
  };
  for (const JointStep& s : m.steps) {
    steps.push_back({{"joint", jointName(s.joint)},
                     {"step_deg", s.step_deg},
                     {"shift_px", {{"left", shift(s.shift[0])}, {"right", shift(s.shift[1])}}},
                     {"back_px", {{"left", shift(s.back[0])}, {"right", shift(s.back[1])}}}});
  }
  nlohmann::json fx = nlohmann::json::object();
  for (int e = 0; e < 2; ++e) fx[eyeName(e)] = r.fx[e] ? nlohmann::json(*r.fx[e]) : nlohmann::json(nullptr);
  return {{"ok", r.ok()},
          {"faults", r.faults},
          {"steps", steps},
          {"stereo_px", shift(m.stereo)},
          {"px_per_deg", {{"left", r.px_per_deg[0]}, {"right", r.px_per_deg[1]}}},
          {"fx", fx}};
}

}  // namespace vergence::calibration
