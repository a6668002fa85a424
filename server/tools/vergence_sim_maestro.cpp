// vergence-sim-maestro: the simulated Maestro served on a pseudo-terminal, so the real termios
// driver (or any Maestro client) can talk to it: `vergence-sim-maestro --link build/ttyVERGENCE`.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vergence/rig/clock.hpp"
#include "vergence/sim/maestro_pty.hpp"
#include "vergence/sim/simulated_maestro.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

struct Options {
  std::string link;
  int channels = 6;
  double slew_deg_s = 500;
  double deadband_qus = 0;
  int device_number = 12;
  std::map<int, std::pair<int, int>> limits;  // channel -> stored min, max (qus)
};

// "CH:MIN:MAX", e.g. "0:4500:7500".
bool parseLimits(const std::string& value, Options& options) {
  int channel = -1, min = 0, max = 0;
  char tail = 0;
  if (std::sscanf(value.c_str(), "%d:%d:%d%c", &channel, &min, &max, &tail) != 3) return false;
  if (channel < 0 || channel > 23 || min < 1 || max > 16383 || min >= max) return false;
  options.limits[channel] = {min, max};
  return true;
}

const char* kUsage =
    "usage: vergence-sim-maestro --link PATH [--channels 6] [--slew-deg-s 500] [--deadband-qus 0]\n"
    "                            [--device-number 12] [--limits CH:MIN:MAX ...]\n"
    "Serves a simulated Pololu Maestro (compact and Pololu protocols) on a pseudo-terminal and\n"
    "symlinks its slave side to PATH until SIGINT or SIGTERM; the link is removed on exit.\n"
    "--limits stores a channel's range in its settings (qus; default 3968:8000, 992..2000 us):\n"
    "like a real Maestro it clamps every target to it and says nothing.\n";

bool parse(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::cerr << "vergence-sim-maestro: " << arg << " needs a value\n" << kUsage;
      return false;
    }
    const std::string value = argv[++i];
    try {
      if (arg == "--link")
        options.link = value;
      else if (arg == "--channels")
        options.channels = std::stoi(value);
      else if (arg == "--slew-deg-s")
        options.slew_deg_s = std::stod(value);
      else if (arg == "--deadband-qus")
        options.deadband_qus = std::stod(value);
      else if (arg == "--device-number")
        options.device_number = std::stoi(value);
      else if (arg == "--limits") {
        if (!parseLimits(value, options)) {
          std::cerr << "vergence-sim-maestro: --limits " << value
                    << ": needs CH:MIN:MAX, channel 0..23, 1 <= MIN < MAX <= 16383\n";
          return false;
        }
      }
      else {
        std::cerr << "vergence-sim-maestro: unknown option " << arg << "\n" << kUsage;
        return false;
      }
    } catch (const std::exception&) {
      std::cerr << "vergence-sim-maestro: " << arg << ": bad value " << value << "\n";
      return false;
    }
  }
  if (options.link.empty()) {
    std::cerr << "vergence-sim-maestro: --link PATH is required\n" << kUsage;
    return false;
  }
  if (options.channels < 1 || options.channels > 24 || options.slew_deg_s <= 0 ||
      options.deadband_qus < 0) {
    std::cerr
        << "vergence-sim-maestro: channels must be 1..24, slew positive, deadband not negative\n";
    return false;
  }
  for (const auto& [channel, range] : options.limits) {
    if (channel >= options.channels) {
      std::cerr << "vergence-sim-maestro: --limits for channel " << channel << ", but there are "
                << options.channels << " channels\n";
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) return 2;

  struct sigaction action {};
  action.sa_handler = onSignal;  // the wait below sees the flag within 50 ms
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);

  vergence::sim::ServoPhysicsParams params;
  params.slew_deg_s = options.slew_deg_s;
  params.deadband_qus = options.deadband_qus;
  std::vector<vergence::sim::ServoPhysicsParams> channels(
      static_cast<std::size_t>(options.channels), params);
  for (const auto& [channel, range] : options.limits) {
    channels[static_cast<std::size_t>(channel)].min_qus = range.first;
    channels[static_cast<std::size_t>(channel)].max_qus = range.second;
  }
  vergence::rig::SteadyClock clock;
  vergence::sim::SimulatedMaestro maestro(clock, std::move(channels), options.device_number);

  // The pty serves on its own thread (and holds the slave open, so the master never sees a
  // hangup between clients); this thread waits for the stop signal.
  std::unique_ptr<vergence::sim::MaestroPty> pty;
  try {
    pty = std::make_unique<vergence::sim::MaestroPty>(maestro, options.link, "--link");
  } catch (const std::exception& e) {
    std::cerr << "vergence-sim-maestro: " << e.what() << "\n";
    return 1;
  }
  std::cout << "vergence-sim-maestro: " << options.channels << " channels on " << options.link
            << " -> " << pty->slaveName() << std::endl;
  while (!g_stop) ::usleep(50000);
  pty.reset();  // stops serving and removes the link
  std::cout << "vergence-sim-maestro: stopped, " << maestro.commandsReceived() << " commands served"
            << std::endl;
  return 0;
}
