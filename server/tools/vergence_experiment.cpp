// vergence-experiment: the seed's depth experiment (its chapter 4) on the simulated rig,
// stepped and headless: a progress bar on stderr, the tables beside the seed's on stdout, and
// CSV, JSON and SVG files in --out. Every mode x baseline x profile given runs on a fresh rig.
// --protocol moving runs issue 11's moving targets instead, for every automatic mode.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "vergence/app/rig_factory.hpp"
#include "vergence/calibration/calibration_service.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/control/controller_factory.hpp"
#include "vergence/experiment/depth_report.hpp"
#include "vergence/experiment/moving_target.hpp"
#include "vergence/experiment/progress_line.hpp"
#include "vergence/experiment/report_files.hpp"
#include "vergence/hub/frame_hub.hpp"
#include "vergence/loop/control_loop.hpp"
#include "vergence/sim/error_profile.hpp"

namespace {

using namespace vergence;

constexpr const char* kUsage =
    "usage: vergence-experiment [--config FILE] [--mode LIST] [--baseline LIST] [--profile LIST]\n"
    "                           [--samples N] [--distances LIST] [--max-frames N] [--read-frames "
    "N]\n"
    "                           [--out DIR] [--quiet] [--protocol depth|moving]\n"
    "                           [--calibrate LIST] [--chessboard] [--latency LIST]\n"
    "                           [--scenario LIST]\n"
    "  --config FILE     the simulated rig to run on (default: built-in defaults); sim.realtime "
    "is\n"
    "                    forced to false: the simulation is stepped, as fast as the machine "
    "allows\n"
    "  --mode LIST       modes, comma-separated (default geometric), e.g. geometric,gradual\n"
    "  --baseline LIST   baselines in mm (default: the configuration's), e.g. 100,250\n"
    "  --profile LIST    simulated error profiles (default: the configuration's), e.g. "
    "ideal,seed-like\n"
    "  --samples N       samples per distance (default 5)\n"
    "  --distances LIST  distances in cm, e.g. 20,45,90, or seed (default: the seed's 18)\n"
    "  --max-frames N    frames to wait for a reading before it counts as failed (default 600)\n"
    "  --read-frames N   further settled frames averaged into a reading (default 4)\n"
    "  --out DIR         write result.json, trials.csv, summary.csv, table.txt, figure_4_2.svg "
    "per\n"
    "                    run and summary.json, tables.txt, figure_5_1.svg over all runs\n"
    "  --quiet           no progress bar\n"
    "  --calibrate LIST  before each run, calibrate the head from known distances straight\n"
    "                    ahead (cm, e.g. 22,45,110: better not on the test list), as\n"
    "                    POST /api/calibration/samples and /solve do\n"
    "  --chessboard      before the known distances (or alone), each eye's lens from the\n"
    "                    simulated chessboard, as POST /api/calibration/procedures/chessboard\n"
    "  --latency LIST    camera latencies in ms, e.g. 0,50,150: each run at each, the frames\n"
    "                    stamped on arrival only and the latency not told to the loop (it\n"
    "                    learns it from its moves); default: the configuration's cameras\n"
    "  --protocol moving issue 11's moving targets (figure-eight at 100 and 300 mm/s, a step from\n"
    "                    150 to 30 cm, a still face at 60 cm) for every automatic mode (or those\n"
    "                    --mode lists), after the calibration --calibrate asks for; writes\n"
    "                    moving.json, moving.csv and moving.md\n"
    "  --scenario LIST   with --protocol moving, only the scenarios whose name contains one of\n"
    "                    these, e.g. 300 (the figure-eight at 300 mm/s) or step\n"
    "Exit status: 0 when every run completed, 1 when one ended early, 2 on bad arguments.\n";

struct Arguments {
  std::string config_path;
  std::vector<std::string> modes{"geometric"};
  std::vector<double> baselines_mm;
  std::vector<std::string> profiles;
  experiment::DepthExperimentOptions options;
  std::string out;
  bool quiet = false;
  bool modes_given = false;
  std::string protocol = "depth";
  std::vector<double> calibrate_mm;  // known distances to calibrate from first
  bool chessboard = false;           // each eye's lens from the board first
  // Camera latencies to run at (ms): arrival stamps only, the latency unknown to the loop
  // unless cameras.latency_ms says it. Empty: the configuration's cameras as they are.
  std::vector<double> latencies_ms;
  // Moving scenarios to run (a part of each name); empty: all of them.
  std::vector<std::string> scenarios;
};

// The configuration for one latency of --latency (nullopt: as configured), and its label.
std::optional<double> latencyAt(const Arguments& args, std::size_t i) {
  if (args.latencies_ms.empty()) return std::nullopt;
  return args.latencies_ms[i];
}

void applyLatency(Config& config, std::optional<double> latency_ms) {
  if (!latency_ms) return;
  config.sim.latency_ms = *latency_ms;
  config.sim.latency_frames = 0;
  config.sim.stamp_exposure = false;
}

std::string latencyLabel(std::optional<double> latency_ms) {
  if (!latency_ms) return "";
  char text[48];
  std::snprintf(text, sizeof text, ", %.0f ms arrival", *latency_ms);
  return text;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

double positiveNumber(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0))
    throw std::invalid_argument(option + ": \"" + text + "\" is not a positive number");
  return value;
}

int wholeNumber(const std::string& option, const std::string& text) {
  const double value = positiveNumber(option, text);
  if (value != static_cast<int>(value))
    throw std::invalid_argument(option + ": \"" + text + "\" is not a whole number");
  return static_cast<int>(value);
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (arg == "--quiet") {
      args.quiet = true;
      continue;
    }
    if (arg == "--chessboard") {
      args.chessboard = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (arg == "--config") {
      args.config_path = value;
    } else if (arg == "--mode") {
      args.modes = splitList(value);
      args.modes_given = true;
    } else if (arg == "--protocol") {
      if (value != "depth" && value != "moving")
        throw std::invalid_argument("--protocol: depth or moving");
      args.protocol = value;
    } else if (arg == "--baseline") {
      args.baselines_mm.clear();
      for (const auto& item : splitList(value))
        args.baselines_mm.push_back(positiveNumber(arg, item));
    } else if (arg == "--profile") {
      args.profiles = splitList(value);
    } else if (arg == "--samples") {
      args.options.samples = wholeNumber(arg, value);
    } else if (arg == "--distances") {
      try {
        args.options.distances_mm = experiment::parseDistancesCm(value);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(arg + ": " + e.what());
      }
    } else if (arg == "--max-frames") {
      args.options.limits.max_frames = wholeNumber(arg, value);
    } else if (arg == "--read-frames") {
      args.options.limits.read_frames = value == "0" ? 0 : wholeNumber(arg, value);
    } else if (arg == "--out") {
      args.out = value;
    } else if (arg == "--latency") {
      for (const std::string& item : splitList(value)) {
        args.latencies_ms.push_back(item == "0" ? 0.0 : positiveNumber("--latency", item));
      }
    } else if (arg == "--scenario") {
      args.scenarios = splitList(value);
      if (args.scenarios.empty()) throw std::invalid_argument("--scenario: give at least one name");
    } else if (arg == "--calibrate") {
      args.calibrate_mm.clear();
      for (const auto& item : splitList(value))
        args.calibrate_mm.push_back(10.0 * positiveNumber(arg, item));
      if (args.calibrate_mm.size() < 2)
        throw std::invalid_argument("--calibrate: give at least two distances (cm)");
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (args.protocol == "moving" && !args.modes_given) {
    args.modes.clear();
    for (const std::string& mode : control::controllerModes()) {
      if (mode != "manual") args.modes.push_back(mode);
    }
  }
  if (args.modes.empty()) throw std::invalid_argument("--mode: give at least one mode");
  for (const std::string& mode : args.modes) {
    experiment::DepthExperimentOptions check = args.options;
    check.mode = mode;
    if (std::string why = experiment::optionsProblem(check); !why.empty())
      throw std::invalid_argument(why);
  }
  return args;
}

// Prints progress on stderr: redrawn in place on a terminal, a line per sample otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, int samples, std::string run)
      : quiet_(quiet),
        terminal_(isatty(STDERR_FILENO) == 1),
        samples_(samples),
        run_(std::move(run)) {}

  void operator()(const experiment::DepthProgress& p) {
    if (quiet_) return;
    const std::string line = experiment::progressLine(p, samples_, run_);
    const bool last = p.phase == "done" || p.phase == "ended";
    if (terminal_) {
      std::cerr << "\r" << line << "\033[K" << (last ? "\n" : "") << std::flush;
    } else if (const int tenth =
                   static_cast<int>(10 * p.trials_done / std::max<std::size_t>(1, p.trials_total));
               last || p.sample != last_sample_ || tenth != last_tenth_) {
      // A log, not a terminal: a line per sample and per tenth of the run.
      std::cerr << line << "\n";
      last_sample_ = p.sample;
      last_tenth_ = tenth;
    }
  }

 private:
  bool quiet_;
  bool terminal_;
  int samples_;
  std::string run_;
  int last_sample_ = -1;
  int last_tenth_ = -1;
};

// The head's own calibration, as a user makes it: the face at each known distance, a sample,
// then the fit (applied to the loop). The calibration file goes to a temporary place.
void calibrate(const Config& run_config, loop::ControlLoop& loop, rig::Rig& rig, hub::FrameHub& hub,
               const Arguments& args) {
  Config config = run_config;
  config.calibration.file = (std::filesystem::temp_directory_path() /
                             ("vergence-experiment-calibration-" + std::to_string(::getpid()) + ".json"))
                                .string();
  std::filesystem::remove(config.calibration.file);
  const std::string mode = loop.status().mode;
  loop.setMode("geometric");
  calibration::CalibrationService service(config, loop, rig, hub);
  if (args.chessboard) {
    if (!args.quiet) std::cerr << "chessboard: each eye's lens" << std::endl;
    service.startProcedure("chessboard");
    const nlohmann::json job = service.waitProcedure();
    if (job.value("state", "") != "done") {
      throw std::runtime_error("chessboard: " + job.value("message", std::string("failed")));
    }
    if (!args.quiet) {
      for (const char* eye : {"left", "right"}) {
        const nlohmann::json& r = job["result"][eye];
        std::fprintf(stderr, "  %-5s fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f k2 %.4f\n", eye,
                     r.value("fx", 0.0), r.value("fy", 0.0), r.value("cx", 0.0),
                     r.value("cy", 0.0), r.value("k1", 0.0), r.value("k2", 0.0));
      }
    }
  }
  if (args.calibrate_mm.empty()) {
    std::filesystem::remove(config.calibration.file);
    loop.setMode(mode);
    return;
  }
  for (double distance : args.calibrate_mm) {
    rig.simulation()->placeTarget({0, 0, distance});
    if (!args.quiet) std::cerr << "calibration sample at " << distance / 10 << " cm" << std::endl;
    service.addSample({0, 0, distance}, true);
  }
  const nlohmann::json fit = service.solve();
  if (!args.quiet) {
    // The simulated head's truth beside the fit, for the reader only: the loop never sees it.
    const sim::ErrorProfile truth = sim::ErrorProfile::fromConfig(config);
    const auto trueValue = [&](const std::string& name) -> std::optional<double> {
      for (Joint joint : kAllJoints) {
        const int j = static_cast<int>(joint);
        const std::string prefix = jointName(joint);
        if (name == prefix + ".offset_deg") return truth.neutral_offset_deg[j];
        if (name == prefix + ".scale") return 1.0 / (1.0 + truth.scale_error[j]);
      }
      if (name == "optical_centre_ahead_mm") return truth.trueOpticalCentreAheadMm(config.rig);
      return std::nullopt;
    };
    double fitted_vergence = 0;
    for (const auto& [name, p] : fit["parameters"].items()) {
      if (name == "left.offset_deg" || name == "right.offset_deg")
        fitted_vergence += p["value"].get<double>();
      if (!p.value("fitted", false)) continue;
      const auto real = trueValue(name);
      std::fprintf(stderr, "  %-24s %10.4f +- %.4f%s\n", name.c_str(), p["value"].get<double>(),
                   p["sigma"].get<double>(),
                   real ? (" (simulated truth " + std::to_string(*real) + ")").c_str() : "");
    }
    const double true_vergence = truth.neutral_offset_deg[static_cast<int>(Joint::Left)] +
                                 truth.neutral_offset_deg[static_cast<int>(Joint::Right)];
    std::fprintf(stderr, "  vergence at neutral      %10.4f deg (simulated truth %.4f)\n",
                 fitted_vergence, true_vergence);
    // Samples straight ahead cannot tell the neck's offset from the eyes turning the same way
    // (left in by d, right out by d): unless pan was fitted, the eyes carry it.
    if (!fit["parameters"]["pan.offset_deg"].value("fitted", false)) {
      std::fprintf(stderr, "  pan offset (not fitted)  %10.4f deg (simulated truth %.4f)\n", 0.0,
                   truth.neutral_offset_deg[static_cast<int>(Joint::Pan)]);
    }
  }
  std::filesystem::remove(config.calibration.file);
  loop.setMode(mode);
}

experiment::RunOutput runOne(const Config& config, const std::string& mode, const Arguments& args,
                             const std::string& run_name) {
  const std::unique_ptr<rig::Rig> rig = app::makeRig(config);
  rig::SimulationControl* simulation = rig->simulation();
  if (simulation == nullptr) {
    throw std::runtime_error(
        "this configuration describes real hardware; vergence-experiment runs on the simulated rig "
        "(on a real head use the server's POST /api/experiments, which prompts the operator)");
  }
  hub::FrameHub hub;
  loop::ControlLoop loop(config, *rig, &hub);
  if (!args.calibrate_mm.empty() || args.chessboard) calibrate(config, loop, *rig, hub, args);
  experiment::SteppedObserver observer(loop);
  experiment::SimulatedPlacer placer(*simulation);
  experiment::Bench bench{loop, observer, placer, rig->clock()};
  experiment::DepthExperimentOptions options = args.options;
  options.mode = mode;
  ProgressPrinter printer(args.quiet, options.samples, run_name);
  experiment::DepthCallbacks callbacks;
  callbacks.progress = [&printer](const experiment::DepthProgress& p) { printer(p); };
  experiment::RunOutput run;
  run.result = experiment::runDepthExperiment(bench, options, {}, callbacks);
  run.summary = experiment::summarise(
      run.result, config, config.sim.profile + (args.calibrate_mm.empty() ? "" : ", calibrated") +
                    (args.chessboard ? ", chessboard" : ""));
  run.name = experiment::runFolderName(run.summary);
  return run;
}

// Every mode on every scenario, each on a fresh rig.
int runMoving(const Config& base, const Arguments& args) {
  std::vector<experiment::MovingResult> results;
  std::vector<experiment::MovingScenario> scenarios;
  for (const auto& scenario : experiment::movingScenarios()) {
    const bool wanted = args.scenarios.empty() ||
                        std::any_of(args.scenarios.begin(), args.scenarios.end(), [&](const std::string& part) {
                          return scenario.name.find(part) != std::string::npos;
                        });
    if (wanted) scenarios.push_back(scenario);
  }
  if (scenarios.empty()) throw std::invalid_argument("--scenario: no moving scenario matches");
  const std::size_t latencies = std::max<std::size_t>(1, args.latencies_ms.size());
  for (std::size_t li = 0; li < latencies; ++li) {
    const std::optional<double> latency = latencyAt(args, li);
    for (const std::string& profile : args.profiles) {
      for (const std::string& mode : args.modes) {
        for (const auto& scenario : scenarios) {
          Config config = base;
          config.sim.profile = profile;
          config.rig.baseline_mm = args.baselines_mm.front();
          applyLatency(config, latency);
          validateConfig(config);
          const std::unique_ptr<rig::Rig> rig = app::makeRig(config);
          rig::SimulationControl* simulation = rig->simulation();
          if (simulation == nullptr)
            throw std::runtime_error("vergence-experiment runs on the simulated rig only");
          hub::FrameHub hub;
          loop::ControlLoop loop(config, *rig, &hub);
          // As the depth protocol does: the head calibrates itself first, when asked to.
          if (!args.calibrate_mm.empty() || args.chessboard) calibrate(config, loop, *rig, hub, args);
          experiment::SteppedObserver observer(loop);
          if (!args.quiet)
            std::cerr << "moving target: " << mode << ", " << scenario.name << ", " << profile
                      << std::endl;
          experiment::MovingResult r =
              experiment::runMovingScenario(loop, observer, *simulation, rig->clock(), mode,
                                            scenario, {rig->cameras().width(), rig->cameras().height()});
          const std::string calibrated = std::string(args.calibrate_mm.empty() ? "" : ", calibrated") +
                                         (args.chessboard ? ", chessboard" : "");
          if (args.profiles.size() > 1 || latency || !calibrated.empty())
            r.mode += " (" + profile + latencyLabel(latency) + calibrated + ")";
          results.push_back(r);
        }
      }
    }
  }
  const std::string table = experiment::movingTable(results);
  std::cout << table;
  if (!args.out.empty()) {
    std::filesystem::create_directories(args.out);
    const std::filesystem::path out(args.out);
    experiment::writeTextFile(out / "moving.md", table);
    experiment::writeTextFile(out / "moving.csv", experiment::movingCsv(results));
    experiment::writeTextFile(out / "moving.json",
                              experiment::movingJson(results).dump(
                                  2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                  "\n");
    std::cout << "files written to " << args.out << "\n";
  }
  bool complete = true;
  for (const auto& r : results) complete = complete && r.error.empty();
  return complete ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  Config base;
  try {
    args = parseArguments(argc, argv);
    if (!args.config_path.empty()) base = loadConfigFile(args.config_path);
    base.sim.realtime = false;
    validateConfig(base);
  } catch (const std::exception& e) {
    std::cerr << "vergence-experiment: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (args.baselines_mm.empty()) args.baselines_mm.push_back(base.rig.baseline_mm);
  if (args.profiles.empty()) args.profiles.push_back(base.sim.profile);
  if (args.protocol == "moving") {
    try {
      return runMoving(base, args);
    } catch (const std::exception& e) {
      std::cerr << "vergence-experiment: " << e.what() << "\n";
      return 2;
    }
  }
  const std::size_t latencies = std::max<std::size_t>(1, args.latencies_ms.size());
  const std::size_t total =
      args.modes.size() * args.baselines_mm.size() * args.profiles.size() * latencies;
  std::vector<experiment::RunOutput> runs;
  bool all_complete = true;
  try {
    for (std::size_t li = 0; li < latencies; ++li) {
      const std::optional<double> latency = latencyAt(args, li);
      for (const std::string& profile : args.profiles) {
        for (double baseline : args.baselines_mm) {
          for (const std::string& mode : args.modes) {
            Config config = base;
            config.sim.profile = profile;
            config.rig.baseline_mm = baseline;
            applyLatency(config, latency);
            validateConfig(config);
            char name[160];
            std::snprintf(name, sizeof name, "%s, %.0f mm, %s%s (run %zu/%zu)", mode.c_str(),
                          baseline, profile.c_str(), latencyLabel(latency).c_str(), runs.size() + 1,
                          total);
            experiment::RunOutput run = runOne(config, mode, args, name);
            std::cout << experiment::depthTable(run.summary);
            if (!run.result.complete) {
              std::cout << "ended early: " << run.result.error << "\n";
              all_complete = false;
            }
            std::cout << std::endl;
            if (!args.out.empty())
              experiment::writeRunFiles(std::filesystem::path(args.out) / run.name, run);
            runs.push_back(std::move(run));
          }
        }
      }
    }
    std::vector<experiment::DepthSummary> summaries;
    for (const auto& run : runs) summaries.push_back(run.summary);
    std::cout << experiment::comparisonTable(summaries);
    if (!args.out.empty()) {
      experiment::writeOverviewFiles(args.out, runs);
      std::cout << "files written to " << args.out << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "vergence-experiment: " << e.what() << "\n";
    return 2;
  }
  return all_complete ? 0 : 1;
}
