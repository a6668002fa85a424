// The whole server in one object: the rig the configuration describes, the control loop, the
// frame hub and the HTTP server, started and stopped in order. Used by main and by the
// in-process API tests (port 0: an ephemeral port).
#pragma once

#include <memory>
#include <string>

#include "vergence/api/client_limiter.hpp"
#include "vergence/api/http_server.hpp"
#include "vergence/api/request_counters.hpp"
#include "vergence/api/services.hpp"
#include "vergence/api/shared_config.hpp"
#include "vergence/calibration/calibration_service.hpp"
#include "vergence/config/config.hpp"
#include "vergence/experiment/experiment_manager.hpp"
#include "vergence/hub/frame_hub.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/loop/frame_tee.hpp"
#include "vergence/record/recorder.hpp"
#include "vergence/mqtt/mqtt_bridge.hpp"
#include "vergence/rig/rig.hpp"

namespace vergence::app {

class Application {
 public:
  // Makes the rig with makeRig (throws std::runtime_error naming the part that failed).
  explicit Application(const Config& config);
  Application(const Config& config, std::unique_ptr<rig::Rig> rig);
  ~Application();
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // Starts the loop, then serves HTTP, then MQTT (when configured); returns the bound port.
  // Throws when it cannot bind.
  int start();
  // MQTT says offline, streams end, HTTP stops, the loop stops, the servos do what
  // servos.on_exit says. Idempotent.
  void stop();

  int port() const { return http_->port(); }
  std::string url() const;
  loop::ControlLoop& loop() { return *loop_; }
  calibration::CalibrationService& calibration() { return *calibration_; }
  hub::FrameHub& hub() { return hub_; }
  record::Recorder& recorder() { return *recorder_; }
  rig::Rig& rig() { return *rig_; }
  const api::HttpServer& http() const { return *http_; }
  api::HttpServer& http() { return *http_; }  // the route fuzz target serves requests through it
  // The MQTT bridge while running with an "mqtt" section, else nullptr.
  const mqtt::MqttBridge* mqtt() const { return mqtt_.get(); }

 private:
  void applyOnExit();
  void startMqtt();

  Config config_;
  std::unique_ptr<rig::Rig> rig_;
  hub::FrameHub hub_;
  std::unique_ptr<record::Recorder> recorder_;  // before the loop: it publishes into it
  loop::FrameTee sinks_;
  std::unique_ptr<loop::ControlLoop> loop_;
  std::unique_ptr<experiment::ExperimentManager> experiments_;
  std::unique_ptr<calibration::CalibrationService> calibration_;
  api::SharedConfig shared_config_;
  api::ClientLimiter stream_clients_;
  api::ClientLimiter event_clients_;
  api::RequestCounters requests_;
  std::unique_ptr<api::Services> services_;
  std::unique_ptr<api::HttpServer> http_;
  std::unique_ptr<mqtt::MqttBridge> mqtt_;
  bool running_ = false;
};

}  // namespace vergence::app
