// Manual mode (the seed's configuration mode): the controller never moves the head; jogs and
// look-at requests from the API do.
#pragma once

#include "vergence/control/controller.hpp"

namespace vergence::control {

class ManualController final : public Controller {
 public:
  std::string name() const override { return "manual"; }
  std::optional<ControlCommand> update(const vision::StereoFaces&, const HeadState&) override {
    return std::nullopt;
  }
  void reset() override {}
  void setContext(const ControlContext&) override {}
};

}  // namespace vergence::control
