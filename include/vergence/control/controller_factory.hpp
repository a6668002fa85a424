// The controller for a mode name; the list of valid names for error messages.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vergence/control/controller.hpp"

namespace vergence::control {

std::vector<std::string> controllerModes();
// nullptr for an unknown mode.
std::unique_ptr<Controller> makeController(const std::string& mode, const ControlContext& context);

}  // namespace vergence::control
