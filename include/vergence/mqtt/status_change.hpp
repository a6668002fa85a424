// When a status is worth publishing at once rather than at the configured rate: the things a
// person or an automation reacts to, not the depth's last digit.
#pragma once

#include <nlohmann/json.hpp>

namespace vergence::mqtt {

// Mode, converged, health state, target, a depth appearing or going, a face appearing or going
// in either eye.
bool notableChange(const nlohmann::json& before, const nlohmann::json& after);

}  // namespace vergence::mqtt
