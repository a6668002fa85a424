// Issue 11's moving-target protocol on the simulated rig: a figure-eight (centre z = 600 mm,
// 300 x 150 mm) at 100 and 300 mm/s, and a step from 150 cm to 30 cm, each after a first
// convergence, scored against the simulation's truth: image error per eye, depth error, time
// off the target, commands per second and the share of frames used.
#pragma once

#include <array>

#include <opencv2/core.hpp>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <string>
#include <vector>

#include "vergence/experiment/fixation.hpp"
#include "vergence/experiment/loop_observer.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/simulation_control.hpp"

namespace vergence::experiment {

struct MovingScenario {
  enum class Kind { FigureEight, Step };
  std::string name;  // figure-eight 100 mm/s | figure-eight 300 mm/s | step 150 -> 30 cm
  Kind kind = Kind::FigureEight;
  double speed_mm_s = 100;
  cv::Vec3d start_mm{0, 0, 600};  // where the head first converges (the path's centre)
  cv::Vec3d step_to_mm{0, 0, 300};
  double width_mm = 300, height_mm = 150;
  double duration_s = 20;
};

std::vector<MovingScenario> movingScenarios();

// An eye further than this from the face (or without it in view) is off the target.
inline constexpr double kOffTargetPx = 10;

struct MovingResult {
  std::string mode;
  std::string scenario;
  bool acquired = false;  // the first convergence before the motion
  std::string error;      // why it did not run to the end
  int frames = 0;
  double duration_s = 0;           // simulated
  std::array<double, 2> rms_px{};  // per eye (left, right), over frames with the face in view
  std::array<double, 2> worst_px{};
  // Per eye, the mean of the face's offset from the image centre (x right, y down): a steady
  // bias (where the loop puts the face) apart from the lag that follows the motion.
  std::array<cv::Point2d, 2> mean_offset_px{};
  int frames_out_of_view = 0;  // the face outside either eye's image
  double depth_rms_mm = 0;     // reading against the true depth, frames with a reading
  double depth_mean_abs_mm = 0;
  int depth_frames = 0;
  double time_lost_s = 0;     // either eye off the target (kOffTargetPx) or out of view
  double commands_per_s = 0;  // servo commands, all joints
  std::array<double, 4> joint_commands_per_s{};  // the same per joint: pan, tilt, left, right
  double frames_used = 0;     // share of the frames received that were measured
  double frames_moving = 0;   // of the frames received, the share measured while moving
  // of the frames received, the share placed within a learnt latency's window by their image
  double frames_timed_by_image = 0;
};

// The simulated rig's camera size gives the image centre the error is measured from.
MovingResult runMovingScenario(loop::ControlLoop& loop, LoopObserver& observer,
                               rig::SimulationControl& simulation, const rig::Clock& clock,
                               const std::string& mode, const MovingScenario& scenario,
                               cv::Size image_size, std::stop_token stop = {});

std::string movingTable(const std::vector<MovingResult>& results);  // Markdown, for the README
std::string movingCsv(const std::vector<MovingResult>& results);
nlohmann::json movingJson(const std::vector<MovingResult>& results);

}  // namespace vergence::experiment
