// Gradual vergence (the seed's equation 3.2, in angles): every settled frame each eye turns by
// a gain times its face's pixel offset, pan moves a share of the vergence asymmetry into the
// neck (the eyes give it back, so the fixation stays), tilt steps by the vertical offset.
#pragma once

#include "vergence/control/acquisition.hpp"
#include "vergence/control/controller.hpp"

namespace vergence::control {

class GradualController final : public Controller {
 public:
  // The share of the vergence asymmetry the neck takes per step.
  static constexpr double kPanShare = 0.3;

  explicit GradualController(const ControlContext& context);
  std::string name() const override { return "gradual"; }
  std::optional<ControlCommand> update(const vision::StereoFaces& faces,
                                       const HeadState& head) override;
  void reset() override { acquisition_.reset(); }
  void setContext(const ControlContext& context) override;

  // One step for a stereo observation (both eyes): pure, for tests.
  std::optional<ControlCommand> step(const vision::StereoFaces& faces, const HeadState& head) const;

 private:
  ControlContext context_;
  Acquisition acquisition_;
};

}  // namespace vergence::control
