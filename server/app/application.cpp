// Wiring and ordered start/stop of rig, loop, hub and HTTP server.
#include "vergence/app/application.hpp"

#include <unistd.h>

#include "vergence/build_paths.hpp"

#include "vergence/api/static_files.hpp"
#include "vergence/app/rig_factory.hpp"
#include "vergence/calibration/calibration_json.hpp"
#include "vergence/log/log.hpp"
#include "vergence/mqtt/mqtt_commands.hpp"
#include "vergence/rig/on_exit.hpp"

namespace vergence::app {

Application::Application(const Config& config) : Application(config, makeRig(config)) {}

Application::Application(const Config& config, std::unique_ptr<rig::Rig> rig)
    : config_(config),
      rig_(std::move(rig)),
      recorder_(std::make_unique<record::Recorder>(config_.recordings, config_.recordingsDir(),
                                                   rig_->cameras().width(), rig_->cameras().height())),
      sinks_({&hub_, recorder_.get()}),
      loop_(std::make_unique<loop::ControlLoop>(config_, *rig_, &sinks_)),
      calibration_(std::make_unique<calibration::CalibrationService>(config_, *loop_, *rig_, hub_)),
      shared_config_(config_),
      stream_clients_(config_.http.max_stream_clients),
      event_clients_(api::kMaxEventClients) {
  experiments_ = std::make_unique<experiment::ExperimentManager>(*loop_, *rig_, config_);
  // The calibration in session.json: what the head runs with (fitted, or nominal when none).
  recorder_->setCalibrationSource([this]() -> nlohmann::json {
    return {{"fitted_at", calibration_->describe().value("fitted_at", nlohmann::json())},
            {"calibration", calibration::toJson(calibration_->current())}};
  });
  services_ = std::make_unique<api::Services>(api::Services{
      *loop_, *calibration_, hub_, *rig_, shared_config_, stream_clients_, event_clients_,
      requests_, *experiments_, api::findWebRoot(config_.http.web_root), *recorder_});
  http_ = std::make_unique<api::HttpServer>(*services_, config_.http);
}

Application::~Application() { stop(); }

int Application::start() {
  calibration_->load();  // before the first cycle: the head starts calibrated
  loop_->start();
  running_ = true;
  try {
    const int port = http_->start();
    startMqtt();
    return port;
  } catch (...) {
    stop();
    throw;
  }
}

void Application::startMqtt() {
  if (!config_.mqtt) return;
  log::addSecret(config_.mqtt->password);  // never in a log line, whatever a library says
  mqtt::MqttBridgeOptions options;
  char host_name[256] = {};
  if (gethostname(host_name, sizeof host_name - 1) != 0) host_name[0] = '\0';
  options.public_url = config_.mqtt->public_url.empty()
                           ? mqtt::defaultPublicUrl(config_.http.bind, port(), host_name)
                           : config_.mqtt->public_url;
  // The token is resolved by now (http.token, http.token_file or VERGENCE_TOKEN, or generated).
  options.control = mqtt::mqttControlEnabled(*config_.mqtt, !config_.http.token.empty());
  options.version = VERGENCE_VERSION;
  options.snapshot_bytes = mqtt::snapshotNeedsToken(config_.http);
  mqtt_ = std::make_unique<mqtt::MqttBridge>(*config_.mqtt, options, *services_);
  mqtt_->start();
}

void Application::stop() {
  if (!running_) return;
  running_ = false;
  if (mqtt_) mqtt_->stop();
  hub_.close();   // wakes every stream and event client so their pool threads return
  http_->stop();
  experiments_->shutdown();  // it watches the loop: it ends before the loop does
  loop_->stop();
  recorder_->stop("server stopped");
  applyOnExit();
}

void Application::applyOnExit() {
  rig::applyOnExit(rig_->servos(), config_.servos, rig_->clock());
}

std::string Application::url() const {
  const std::string host = config_.http.bind == "0.0.0.0" ? "127.0.0.1" : config_.http.bind;
  return "http://" + host + ":" + std::to_string(port());
}

}  // namespace vergence::app
