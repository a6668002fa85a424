// Who puts the target where the experiment needs it: the simulated rig places it itself; on
// real hardware a person does, prompted ("put the face 40 cm straight ahead, then press Next")
// and confirmed from the API.
#pragma once

#include <condition_variable>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <stop_token>
#include <string>

#include "vergence/rig/simulation_control.hpp"

namespace vergence::experiment {

class TargetPlacer {
 public:
  virtual ~TargetPlacer() = default;
  // Puts the target at `point_mm` (head frame); false when stopped before it was there.
  virtual bool place(const cv::Vec3d& point_mm, std::stop_token stop) = 0;
};

class SimulatedPlacer final : public TargetPlacer {
 public:
  explicit SimulatedPlacer(rig::SimulationControl& simulation) : simulation_(simulation) {}
  bool place(const cv::Vec3d& point_mm, std::stop_token stop) override;

 private:
  rig::SimulationControl& simulation_;
};

// The operator's side. place() runs on the experiment's thread and waits; prompt() and
// confirm() are called from the API's threads.
class OperatorPlacer final : public TargetPlacer {
 public:
  bool place(const cv::Vec3d& point_mm, std::stop_token stop) override;
  // What the operator is asked to do now, if anything.
  std::optional<std::string> prompt() const;
  // The operator has done it ("Next"); false when nothing was asked.
  bool confirm();

 private:
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  std::optional<std::string> prompt_;
  bool confirmed_ = false;
};

// "put the face 40 cm straight ahead, then press Next", or the point for one off the axis.
std::string operatorPrompt(const cv::Vec3d& point_mm);

}  // namespace vergence::experiment
