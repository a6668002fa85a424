// The loop re-run on a recording, stepped (see replay_runner.hpp).
#include "vergence/app/replay_runner.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "vergence/app/replay_rig.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/loop/control_loop.hpp"

namespace vergence::app {

namespace {

// Collects the loop's annotations with the recorded frame they came from.
class Collector final : public loop::FrameSink {
 public:
  explicit Collector(const rig::ReplayStereoCamera& camera) : camera_(camera) {}
  void publish(const rig::StereoFrame&, const loop::Annotations& annotations) override {
    const auto index = camera_.lastIndex();
    if (index) frames.push_back({*index, annotations});
  }
  std::vector<ReplayedFrame> frames;

 private:
  const rig::ReplayStereoCamera& camera_;
};

}  // namespace

Config recordedConfig(const rig::Recording& recording) {
  const std::string file = (std::filesystem::path(recording.folder()) / rig::kSessionFile).string();
  const auto it = recording.session().find("config");
  if (it == recording.session().end() || !it->is_object()) {
    throw ConfigError(file + ": no \"config\" object");
  }
  // Only what drives the loop matters to a replay: the recording machine's network settings
  // (a bind that needs a token, which session.json leaves out; a broker) are not carried over.
  nlohmann::json document = *it;
  for (const char* key : {"http", "mqtt"}) document.erase(key);
  try {
    return configFromJson(document);
  } catch (const ConfigError& e) {
    throw ConfigError(file + ": config: " + e.what());
  }
}

ReplayResult replayRecording(Config config, const std::string& folder) {
  config.cameras.left = config.cameras.right = std::string(kReplayPrefix) + folder;
  config.servos.device = "sim";
  config.recordings.replay_realtime = false;
  config.recordings.replay_loop = false;
  validateConfig(config);
  ReplayRig rig(config);
  Collector collector(rig.replay());
  loop::ControlLoop loop(config, rig, &collector);
  // Every frame once: a frame that does not decode is skipped (and named), the rest go on.
  const std::size_t frames = rig.recording().frames().size();
  for (std::size_t attempt = 0; attempt < frames + 1 && !rig.replay().finished(); ++attempt) {
    loop.step(0.0);
  }
  return {std::move(collector.frames), rig.replay().firstError()};
}

}  // namespace vergence::app
