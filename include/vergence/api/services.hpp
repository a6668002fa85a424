// What the route areas may use: the loop (commands, status), the frame hub, the rig (only for
// its simulation control), the running configuration, the client caps and the experiments.
// Borrowed, not owned.
#pragma once

#include <string>

#include "vergence/api/client_limiter.hpp"
#include "vergence/api/request_counters.hpp"
#include "vergence/api/shared_config.hpp"
#include "vergence/experiment/experiment_manager.hpp"
#include "vergence/calibration/calibration_service.hpp"
#include "vergence/hub/frame_hub.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/record/recorder.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::api {

struct Services {
  loop::ControlLoop& loop;
  calibration::CalibrationService& calibration;
  hub::FrameHub& hub;
  rig::Rig& rig;
  SharedConfig& config;
  ClientLimiter& streams;   // MJPEG clients, http.max_stream_clients
  ClientLimiter& events;    // SSE clients
  RequestCounters& requests;
  experiment::ExperimentManager& experiments;
  std::string web_root;     // folder of index.html, app.js, style.css
  record::Recorder& recorder;  // POST/DELETE/GET /api/recordings
};

}  // namespace vergence::api
