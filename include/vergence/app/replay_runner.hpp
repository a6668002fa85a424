// Re-runs the control loop, stepped, on a recording (cameras "replay:DIR", servos a dry run)
// and collects what it saw and decided on each recorded frame: vergence-replay's engine and
// the round-trip tests'. Runs on the caller's thread, once through the recording.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "vergence/config/config.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/rig/recording.hpp"

namespace vergence::app {

struct ReplayedFrame {
  std::size_t index = 0;          // the recorded frame (frames.jsonl line index + 1)
  loop::Annotations annotations;  // the replayed loop's
};

struct ReplayResult {
  std::vector<ReplayedFrame> frames;
  std::string error;  // the first frame that could not be played (file and line); empty: none
};

// `config` is the loop's configuration; its cameras become replay:`folder`, stepped and not
// looping, and its servos the simulated dry run. Throws ConfigError / RecordingError when the
// folder is not a recording.
ReplayResult replayRecording(Config config, const std::string& folder);

// The configuration a recording was made with (session.json "config"), or a ConfigError
// naming session.json when it holds none this program can read.
Config recordedConfig(const rig::Recording& recording);

}  // namespace vergence::app
