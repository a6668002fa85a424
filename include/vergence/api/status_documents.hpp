// The status and health documents, the same for every way out of the server: HTTP
// (/api/status, /api/health) and MQTT (<prefix>/status).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "vergence/api/services.hpp"

namespace vergence::api {

// GET /api/status: the loop's status with the list of modes.
nlohmann::json statusJson(const Services& services);

// GET /api/health: ok, degraded or down, with the reasons per check (cameras, servos, loop).
struct HealthReport {
  nlohmann::json body;
  bool down = false;  // 503 over HTTP
};
HealthReport healthReport(Services& services);

}  // namespace vergence::api
