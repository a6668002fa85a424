// Geometric vergence (the seed's Algorithm 2, done right): the face is triangulated from both
// eyes' rays through the camera model and every joint is commanded at once from the inverse
// kinematics: pan makes the vergence symmetric, tilt levels the face, each eye gets its whole
// correction in one command. Triggers: continuous, or one fixation per request.
#pragma once

#include "vergence/control/acquisition.hpp"
#include "vergence/control/controller.hpp"

namespace vergence::control {

class GeometricController final : public Controller {
 public:
  explicit GeometricController(const ControlContext& context);
  std::string name() const override { return "geometric"; }
  std::optional<ControlCommand> update(const vision::StereoFaces& faces,
                                       const HeadState& head) override;
  void reset() override;
  bool requestFixation() override;
  void setContext(const ControlContext& context) override;

  // The fixation for a stereo observation (both eyes): pure, for tests.
  std::optional<ControlCommand> fixation(const vision::StereoFaces& faces,
                                         const HeadState& head) const;

 private:
  ControlContext context_;
  Acquisition acquisition_;
  bool fixation_requested_ = false;
};

}  // namespace vergence::control
