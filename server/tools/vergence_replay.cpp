// vergence-replay: re-runs the control loop, stepped, on a recording and prints what it saw and
// decided beside what was recorded: `vergence-replay state/recordings/20240611-153012 --mode
// gradual`.
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "vergence/app/replay_runner.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/record/replay_report.hpp"

namespace {

constexpr const char* kUsage =
    "usage: vergence-replay DIR [--mode MODE] [--config FILE] [--json] [--summary]\n"
    "Re-runs the control loop, stepped, on the recording in DIR (servos as a dry run) and prints\n"
    "the recorded decisions beside the new ones, frame by frame (faces found, depth, commands),\n"
    "then a summary.\n"
    "  --mode MODE    the replayed loop's mode (default: the recorded one)\n"
    "  --config FILE  the replayed loop's configuration (default: the recorded one, session.json)\n"
    "  --json         the report as JSON\n"
    "  --summary      only the summary\n"
    "Exit status: 0 done, 1 the recording cannot be played (the file and frame are named),\n"
    "2 bad arguments or configuration.\n";

struct Options {
  std::string folder;
  std::optional<std::string> mode;
  std::optional<std::string> config;
  bool json = false;
  bool rows = true;
};

std::optional<Options> parse(int argc, char** argv, int& exit_code) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      exit_code = 0;
      return std::nullopt;
    } else if (arg == "--mode" && has_value) {
      options.mode = argv[++i];
    } else if (arg == "--config" && has_value) {
      options.config = argv[++i];
    } else if (arg == "--json") {
      options.json = true;
    } else if (arg == "--summary") {
      options.rows = false;
    } else if (!arg.empty() && arg[0] != '-' && options.folder.empty()) {
      options.folder = arg;
    } else {
      std::cerr << "vergence-replay: unknown or incomplete argument " << arg << "\n" << kUsage;
      exit_code = 2;
      return std::nullopt;
    }
  }
  if (options.folder.empty()) {
    std::cerr << "vergence-replay: which recording? (a folder)\n" << kUsage;
    exit_code = 2;
    return std::nullopt;
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vergence;
  int exit_code = 0;
  const auto options = parse(argc, argv, exit_code);
  if (!options) return exit_code;

  std::shared_ptr<const rig::Recording> recording;
  try {
    recording = rig::Recording::open(options->folder);
  } catch (const rig::RecordingError& e) {
    std::cerr << "vergence-replay: " << e.what() << "\n";
    return 1;
  }

  Config config;
  try {
    config = options->config ? loadConfigFile(*options->config) : app::recordedConfig(*recording);
    if (options->mode) {
      const auto modes = loop::ControlLoop::modes();
      if (std::find(modes.begin(), modes.end(), *options->mode) == modes.end()) {
        std::string list;
        for (const auto& m : modes) list += (list.empty() ? "" : ", ") + m;
        throw ConfigError("--mode: \"" + *options->mode + "\" is not one of " + list);
      }
      config.control.mode = *options->mode;
    }
  } catch (const ConfigError& e) {
    std::cerr << "vergence-replay: " << e.what() << "\n";
    return 2;
  }

  app::ReplayResult result;
  try {
    result = app::replayRecording(config, options->folder);
  } catch (const ConfigError& e) {
    std::cerr << "vergence-replay: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vergence-replay: " << e.what() << "\n";
    return 1;
  }

  std::vector<std::pair<std::size_t, record::Decision>> replayed;
  for (const auto& frame : result.frames)
    replayed.emplace_back(frame.index, record::decisionOf(frame.annotations));
  const record::ReplayReport report = record::compareDecisions(recording->frames(), replayed);
  if (options->json) {
    nlohmann::json document = record::toJson(report);
    if (!options->rows) document.erase("rows");
    document["recording"] = recording->folder();
    document["error"] =
        result.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(result.error);
    std::cout << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << "recording " << recording->folder() << ": " << recording->frames().size()
              << " frames, " << recording->durationS() << " s; replayed in " << config.control.mode
              << " mode\n"
              << record::formatReport(report, options->rows);
  }
  if (!result.error.empty()) {
    std::cerr << "vergence-replay: " << result.error << "\n";
    return 1;
  }
  return 0;
}
