// The moving-target protocol: first convergence, then the motion, scored frame by frame.
#include "vergence/experiment/moving_target.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vergence::experiment {

namespace {

std::uint64_t totalMoves(const loop::LoopStatus& s) {
  std::uint64_t total = 0;
  for (const auto& joint : s.servos) total += joint.moves;
  return total;
}

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

}  // namespace

std::vector<MovingScenario> movingScenarios() {
  MovingScenario slow;
  slow.name = "figure-eight 100 mm/s";
  slow.speed_mm_s = 100;
  MovingScenario fast = slow;
  fast.name = "figure-eight 300 mm/s";
  fast.speed_mm_s = 300;
  MovingScenario step;
  step.name = "step 150 -> 30 cm";
  step.kind = MovingScenario::Kind::Step;
  step.start_mm = {0, 0, 1500};
  step.step_to_mm = {0, 0, 300};
  step.duration_s = 5;
  // The figure-eight's centre held still: where the loop keeps a face that does not move, and
  // the depth there (the issue asks pursuit for geometric's depth on a still target).
  MovingScenario still;
  still.name = "still at 60 cm";
  still.kind = MovingScenario::Kind::Step;
  still.start_mm = slow.start_mm;
  still.step_to_mm = slow.start_mm;
  still.duration_s = 5;
  return {slow, fast, step, still};
}

MovingResult runMovingScenario(loop::ControlLoop& loop, LoopObserver& observer,
                               rig::SimulationControl& simulation, const rig::Clock& clock,
                               const std::string& mode, const MovingScenario& scenario,
                               cv::Size image_size, std::stop_token stop) {
  MovingResult out;
  out.mode = mode;
  out.scenario = scenario.name;
  if (std::string why = switchMode(loop, observer, mode, stop); !why.empty()) {
    out.error = why;
    return out;
  }
  // First convergence where the motion starts.
  FixationWatch first;
  observer.drain();
  first.before = observer.latest();
  simulation.placeTarget(scenario.start_mm);
  first.placed_at_s = clock.now();
  first.rule = ReadingRule::AfterConvergence;
  first.mode = mode;
  first.limits.max_frames = 900;
  const FixationResult settled = watchFixation(observer, first, stop);
  out.acquired = settled.converged;
  if (!settled.converged) {
    out.error = "no first convergence: " + settled.failure;
    return out;
  }
  const loop::LoopStatus before = observer.latest();
  if (scenario.kind == MovingScenario::Kind::FigureEight) {
    SimTargetConfig motion;
    motion.motion = SimMotion::FigureEight;
    motion.position_mm = {scenario.start_mm[0], scenario.start_mm[1], scenario.start_mm[2]};
    motion.speed_mm_s = scenario.speed_mm_s;
    motion.width_mm = scenario.width_mm;
    motion.height_mm = scenario.height_mm;
    simulation.setTargetMotion(motion);
  } else {
    simulation.placeTarget(scenario.step_to_mm);
  }
  const double t0 = clock.now();
  const cv::Point2d centre(image_size.width / 2.0, image_size.height / 2.0);
  std::array<double, 2> sum2{};
  std::array<cv::Point2d, 2> offset_sum{};
  std::array<int, 2> seen{};
  double depth_sum2 = 0, depth_abs = 0, last_t = t0;
  loop::LoopStatus last = before;
  int silent = 0;
  while (true) {
    if (stop.stop_requested()) {
      out.error = "stopped";
      break;
    }
    const auto frame = observer.next(1.0);
    if (!frame) {
      if (++silent >= kMaxSilentWaits) {
        out.error = "no frames from the cameras";
        break;
      }
      continue;
    }
    silent = 0;
    if (frame->exposure_s < t0) continue;
    if (frame->status.mode != mode) {
      out.error = "the mode changed to " + frame->status.mode;
      break;
    }
    last = frame->status;
    // The truth now; stepped, "now" is this frame's arrival (its exposure plus the camera's
    // latency; the loop has not moved since).
    const rig::SimulationState truth = simulation.simulationState();
    const double dt = truth.time_s - last_t;
    last_t = truth.time_s;
    ++out.frames;
    bool off = false;
    for (int eye = 0; eye < 2; ++eye) {
      const auto& p = truth.target_px[eye];
      const bool inside =
          p && p->x >= 0 && p->y >= 0 && p->x <= image_size.width && p->y <= image_size.height;
      if (!inside) {
        off = true;
        continue;
      }
      const double e = cv::norm(*p - centre);
      sum2[eye] += e * e;
      offset_sum[eye] += *p - centre;
      ++seen[eye];
      out.worst_px[eye] = std::max(out.worst_px[eye], e);
      off = off || e > kOffTargetPx;
    }
    if (off) out.time_lost_s += dt;
    if (last.depth_mm) {
      const double e = *last.depth_mm - truth.true_depth_mm;
      depth_sum2 += e * e;
      depth_abs += std::abs(e);
      ++out.depth_frames;
    }
    if (truth.time_s - t0 >= scenario.duration_s) break;
  }
  out.duration_s = last_t - t0;
  for (int eye = 0; eye < 2; ++eye) {
    out.rms_px[eye] = seen[eye] ? std::sqrt(sum2[eye] / seen[eye]) : 0;
    if (seen[eye]) out.mean_offset_px[eye] = offset_sum[eye] / seen[eye];
  }
  out.frames_out_of_view = out.frames - std::min(seen[0], seen[1]);
  if (out.depth_frames) {
    out.depth_rms_mm = std::sqrt(depth_sum2 / out.depth_frames);
    out.depth_mean_abs_mm = depth_abs / out.depth_frames;
  }
  if (out.duration_s > 0) {
    out.commands_per_s =
        static_cast<double>(totalMoves(last) - totalMoves(before)) / out.duration_s;
    for (std::size_t j = 0; j < 4; ++j) {
      out.joint_commands_per_s[j] =
          static_cast<double>(last.servos[j].moves - before.servos[j].moves) / out.duration_s;
    }
  }
  // Of the frames the cameras delivered (`frame` counts only the measured ones).
  const double frames = static_cast<double>(last.frames_received - before.frames_received);
  if (frames > 0) {
    out.frames_used = static_cast<double>(last.frames_processed - before.frames_processed) / frames;
    out.frames_moving =
        static_cast<double>(last.frames_moving - before.frames_moving) / frames;
    out.frames_timed_by_image =
        static_cast<double>(last.frames_timed_by_image - before.frames_timed_by_image) / frames;
  }
  return out;
}

std::string movingTable(const std::vector<MovingResult>& results) {
  std::ostringstream out;
  out << "| mode | target | RMS px left / right | worst px | depth error RMS (mm) | time lost (s) "
         "| "
         "commands/s | frames used (while moving) |\n|---|---|---|---|---|---|---|---|\n";
  for (const MovingResult& r : results) {
    out << "| " << r.mode << " | " << r.scenario << " | ";
    if (!r.error.empty() && r.frames == 0) {
      out << r.error << " | | | | | |\n";
      continue;
    }
    out << format("%.1f", r.rms_px[0]) << " / " << format("%.1f", r.rms_px[1]) << " | "
        << format("%.1f", std::max(r.worst_px[0], r.worst_px[1])) << " | "
        << format("%.1f", r.depth_rms_mm) << " | " << format("%.2f", r.time_lost_s) << " of "
        << format("%.0f", r.duration_s) << " | " << format("%.1f", r.commands_per_s) << " | "
        << format("%.0f %%", 100 * r.frames_used) << " ("
        << format("%.0f %%", 100 * r.frames_moving) << ") |" << (r.error.empty() ? "" : " " + r.error)
        << "\n";
  }
  return out.str();
}

std::string movingCsv(const std::vector<MovingResult>& results) {
  std::ostringstream out;
  out << "mode,scenario,acquired,frames,duration_s,rms_px_left,rms_px_right,worst_px_left,worst_px_"
         "right,"
         "frames_out_of_view,depth_rms_mm,depth_mean_abs_mm,time_lost_s,commands_per_s,frames_used,"
         "frames_moving,error\n";
  for (const MovingResult& r : results) {
    out << r.mode << "," << r.scenario << "," << (r.acquired ? 1 : 0) << "," << r.frames << ","
        << format("%.3f", r.duration_s) << "," << format("%.3f", r.rms_px[0]) << ","
        << format("%.3f", r.rms_px[1]) << "," << format("%.3f", r.worst_px[0]) << ","
        << format("%.3f", r.worst_px[1]) << "," << r.frames_out_of_view << ","
        << format("%.3f", r.depth_rms_mm) << "," << format("%.3f", r.depth_mean_abs_mm) << ","
        << format("%.3f", r.time_lost_s) << "," << format("%.3f", r.commands_per_s) << ","
        << format("%.4f", r.frames_used) << "," << format("%.4f", r.frames_moving) << ","
        << r.error << "\n";
  }
  return out.str();
}

nlohmann::json movingJson(const std::vector<MovingResult>& results) {
  nlohmann::json runs = nlohmann::json::array();
  for (const MovingResult& r : results) {
    runs.push_back({{"mode", r.mode},
                    {"scenario", r.scenario},
                    {"acquired", r.acquired},
                    {"error", r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error)},
                    {"frames", r.frames},
                    {"duration_s", r.duration_s},
                    {"rms_px", {{"left", r.rms_px[0]}, {"right", r.rms_px[1]}}},
                    {"worst_px", {{"left", r.worst_px[0]}, {"right", r.worst_px[1]}}},
                    {"mean_offset_px",
                     {{"left", {{"x", r.mean_offset_px[0].x}, {"y", r.mean_offset_px[0].y}}},
                      {"right", {{"x", r.mean_offset_px[1].x}, {"y", r.mean_offset_px[1].y}}}}},
                    {"frames_out_of_view", r.frames_out_of_view},
                    {"depth_rms_mm", r.depth_rms_mm},
                    {"depth_mean_abs_mm", r.depth_mean_abs_mm},
                    {"depth_frames", r.depth_frames},
                    {"time_lost_s", r.time_lost_s},
                    {"off_target_px", kOffTargetPx},
                    {"commands_per_s", r.commands_per_s},
                    {"joint_commands_per_s",
                     {{"pan", r.joint_commands_per_s[0]}, {"tilt", r.joint_commands_per_s[1]},
                      {"left", r.joint_commands_per_s[2]}, {"right", r.joint_commands_per_s[3]}}},
                    {"frames_used", r.frames_used},
                    {"frames_moving", r.frames_moving},
                    {"frames_timed_by_image", r.frames_timed_by_image}});
  }
  return {{"protocol", "moving"}, {"runs", runs}};
}

}  // namespace vergence::experiment
