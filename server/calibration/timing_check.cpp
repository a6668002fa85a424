// Latency from the first frame that shows a commanded step.
#include "vergence/calibration/timing_check.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

namespace vergence::calibration {

namespace {

cv::Mat eyeGrey(const hub::HubFrame& frame, int eye) {
  return correlationImage(eye == 0 ? frame.frame().left.image : frame.frame().right.image);
}

double stampOf(const hub::HubFrame& frame, int eye) {
  return eye == 0 ? frame.frame().left.timestamp_s : frame.frame().right.timestamp_s;
}

std::shared_ptr<const hub::HubFrame> nextFrame(FrameTap& tap) {
  auto frame = tap.next();
  if (!frame) throw std::runtime_error("the cameras gave no frame for a second");
  return frame;
}

double arrivalOf(const hub::HubFrame& frame, int eye) {
  return eye == 0 ? frame.frame().left.arrival_s : frame.frame().right.arrival_s;
}

// After a command, frames until the eye's image is still (three in a row within 0.3 px); the
// last one. Frames that arrive within `blind_s` of the first are skipped: a late camera still
// shows the view from before the command, as still as can be, and a reference taken there
// would see the command's own move as the step's (the measured latency a frame or more short).
std::shared_ptr<const hub::HubFrame> still(FrameTap& tap, int eye, int budget, double blind_s) {
  auto frame = nextFrame(tap);
  const double first_arrival = arrivalOf(*frame, eye);
  for (int i = 0; i < budget && arrivalOf(*frame, eye) < first_arrival + blind_s; ++i) {
    frame = nextFrame(tap);
  }
  cv::Mat last = eyeGrey(*frame, eye);
  for (int i = 0, calm = 0; i < budget && calm < 3; ++i) {
    frame = nextFrame(tap);
    cv::Mat now = eyeGrey(*frame, eye);
    calm = cv::norm(measureShiftPrepared(last, now).shift) < 0.3 ? calm + 1 : 0;
    last = now;
  }
  return frame;
}

}  // namespace

void combineBounds(EyeTiming& t, double period) {
  if (t.trials.empty()) return;
  double low = -1e9, high = 1e9;
  for (const TimingBound& b : t.trials) {
    low = std::max(low, b.low_s);
    high = std::min(high, b.high_s);
  }
  if (low <= high) {
    t.error_s = 0.5 * (low + high);
    t.uncertainty_s = 0.5 * (high - low);
  } else {
    std::vector<double> middles;
    for (const TimingBound& b : t.trials) middles.push_back(0.5 * (b.low_s + b.high_s));
    std::nth_element(middles.begin(), middles.begin() + middles.size() / 2, middles.end());
    t.error_s = middles[middles.size() / 2];
    t.uncertainty_s = 0.5 * period;
  }
  t.latency_s = std::max(0.0, t.latency_before_s + *t.error_s);
}

std::array<EyeTiming, 2> measureTiming(FrameTap& tap, const std::array<double, 2>& latency_now_s,
                                       const TimingOptions& options, const Progress& progress) {
  loop::ControlLoop& loop = tap.loop();
  const std::string mode = loop.status().mode;
  loop.setMode("manual");
  loop.recenter();
  std::array<EyeTiming, 2> result;
  std::mt19937 rng(12345);
  double period = 1.0 / 30;
  try {
    for (int eye = 0; eye < 2; ++eye) {
      const Joint joint = eye == 0 ? Joint::Left : Joint::Right;
      result[eye].latency_before_s = latency_now_s[eye];
      const int budget = std::max(10, static_cast<int>(options.wait_s * 60));
      for (int trial = 0; trial < options.trials; ++trial) {
        if (progress) {
          progress((eye * options.trials + trial) / (2.0 * options.trials),
                   std::string("stepping the ") + (eye == 0 ? "left" : "right") + " eye");
        }
        // Every trial a single step up in pulse from neutral: a step down is two commands (the
        // eyes arrive from below), and the first of them would start the move unseen.
        loop.recenter();
        auto before = still(tap, eye, budget, options.wait_s);
        const cv::Mat reference = eyeGrey(*before, eye);
        // A different phase of the frame clock each time (real time only: a stepped loop's
        // frames come at exact multiples of the period anyway).
        if (loop.running()) {
          std::this_thread::sleep_for(std::chrono::duration<double>(
              std::uniform_real_distribution<double>(0, period)(rng)));
        }
        const std::uint64_t commands_before = loop.status().servos[static_cast<int>(joint)].moves;
        loop.jog(joint, options.step_deg * options.pulse_up_sign[eye]);
        // Frames from the step on: the last one that still shows the old view, the first new one.
        double last_unmoved = stampOf(*before, eye);
        std::optional<double> first_moved;
        for (int i = 0; i < budget && !first_moved; ++i) {
          const auto frame = nextFrame(tap);
          const double moved = cv::norm(measureShiftPrepared(reference, eyeGrey(*frame, eye)).shift);
          const double stamp = stampOf(*frame, eye);
          if (moved > options.motion_px) {
            first_moved = stamp;
          } else {
            last_unmoved = std::max(last_unmoved, stamp);
          }
        }
        // When the loop sent the step (the status says once it has; before the move showed).
        const loop::LoopStatus sent = loop.status();
        // One command exactly: a step sent in two is timed from its second (see pulse_up_sign).
        if (!first_moved || sent.servos[static_cast<int>(joint)].moves != commands_before + 1) continue;
        const double start_s = sent.last_command_s + options.dead_time_s;
        // The moved frame really was exposed after start_s and the one before it before: the
        // stamps are late by more than last_unmoved - start_s and by at most first - start_s.
        result[eye].trials.push_back({last_unmoved - start_s, *first_moved - start_s});
        period = std::clamp(*first_moved - last_unmoved, 0.005, 0.5);
      }
      combineBounds(result[eye], period);
    }
  } catch (...) {
    loop.setMode(mode);
    throw;
  }
  loop.setMode(mode);
  if (progress) progress(1.0, "done");
  return result;
}

nlohmann::json toJson(const std::array<EyeTiming, 2>& timing) {
  nlohmann::json j = nlohmann::json::object();
  for (int e = 0; e < 2; ++e) {
    const EyeTiming& t = timing[e];
    nlohmann::json trials = nlohmann::json::array();
    for (const TimingBound& b : t.trials) trials.push_back({{"low_ms", 1000 * b.low_s}, {"high_ms", 1000 * b.high_s}});
    j[e == 0 ? "left" : "right"] = {
        {"trials", trials},
        {"latency_before_ms", 1000 * t.latency_before_s},
        {"error_ms", t.error_s ? nlohmann::json(1000 * *t.error_s) : nlohmann::json(nullptr)},
        {"uncertainty_ms", 1000 * t.uncertainty_s},
        {"latency_ms", t.latency_s ? nlohmann::json(1000 * *t.latency_s) : nlohmann::json(nullptr)}};
  }
  return j;
}

}  // namespace vergence::calibration
