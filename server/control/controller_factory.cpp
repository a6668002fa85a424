// Mode name to controller.
#include "vergence/control/controller_factory.hpp"

#include "vergence/control/fuzzy_controller.hpp"
#include "vergence/control/geometric_controller.hpp"
#include "vergence/control/gradual_controller.hpp"
#include "vergence/control/manual_controller.hpp"
#include "vergence/control/pursuit_controller.hpp"

namespace vergence::control {

std::vector<std::string> controllerModes() { return {"geometric", "gradual", "fuzzy", "pursuit", "manual"}; }

std::unique_ptr<Controller> makeController(const std::string& mode, const ControlContext& context) {
  if (mode == "geometric") return std::make_unique<GeometricController>(context);
  if (mode == "gradual") return std::make_unique<GradualController>(context);
  if (mode == "fuzzy") return std::make_unique<FuzzyController>(context);
  if (mode == "pursuit") return std::make_unique<PursuitController>(context);
  if (mode == "manual") return std::make_unique<ManualController>();
  return nullptr;
}

}  // namespace vergence::control
