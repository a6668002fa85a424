// One registration function per API area; each keeps its routes next to its handlers.
#pragma once

#include "vergence/api/router.hpp"
#include "vergence/api/services.hpp"

namespace vergence::api {

// status, mode, recenter, jog, look, fixate, depth history
void registerControlRoutes(Router& router, Services& services);
// /api/calibration (samples, solve, parameters, back to nominal)
void registerCalibrationRoutes(Router& router, Services& services);
// GET / PATCH /api/config
void registerConfigRoutes(Router& router, Services& services);
// /api/health and /metrics
void registerHealthRoutes(Router& router, Services& services);
// /api/sim, /api/sim/target (404 on hardware)
void registerSimRoutes(Router& router, Services& services);
// /stream/*.mjpg, /snapshot/*.jpg and the mjpg-streamer URLs on /
void registerStreamRoutes(Router& router, Services& services);
// /api/events (Server-Sent Events)
void registerEventRoutes(Router& router, Services& services);
// /api/experiments (the seed's depth experiment beside the live loop)
void registerExperimentRoutes(Router& router, Services& services);
// /api/recordings: start, stop, list, delete
void registerRecordingRoutes(Router& router, Services& services);
// the dashboard's static files
void registerStaticRoutes(Router& router, Services& services);
// /api/openapi.json, made from every route registered before it
void registerOpenApiRoutes(Router& router);

}  // namespace vergence::api
