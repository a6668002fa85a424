// vergence-server: arguments, configuration, wiring, signals; nothing else.
#include "vergence/build_paths.hpp"
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include <pthread.h>

#include <nlohmann/json.hpp>

#include "vergence/app/application.hpp"
#include "vergence/config/config_loader.hpp"

namespace {

constexpr const char* kUsage =
    "usage: vergence-server [--config FILE] [--bind ADDR] [--port N] [--check-config] [--help] [--version]\n"
    "  --config FILE    JSON configuration (default: built-in defaults, the simulated rig)\n"
    "  --bind ADDR      override http.bind\n"
    "  --port N         override http.port (0: any free port, printed at start)\n"
    "  --check-config   print the effective configuration and exit (2 when it is refused)\n";

struct Arguments {
  std::string config_path;
  std::optional<std::string> bind;
  std::optional<int> port;
  bool check_only = false;
};

// nullopt after printing why (exit code in `exit_code`).
std::optional<Arguments> parseArguments(int argc, char** argv, int& exit_code) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      exit_code = 0;
      return std::nullopt;
    } else if (arg == "--version") {
      std::cout << "vergence-server " << VERGENCE_VERSION << "\n";
      exit_code = 0;
      return std::nullopt;
    } else if (arg == "--config" && has_value) {
      args.config_path = argv[++i];
    } else if (arg == "--bind" && has_value) {
      args.bind = argv[++i];
    } else if (arg == "--port" && has_value) {
      char* end = nullptr;
      const long port = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || port < 0 || port > 65535) {
        std::cerr << "vergence-server: --port " << argv[i] << " is not a port (0-65535)\n";
        exit_code = 2;
        return std::nullopt;
      }
      args.port = static_cast<int>(port);
    } else if (arg == "--check-config") {
      args.check_only = true;
    } else {
      std::cerr << "vergence-server: unknown or incomplete argument " << arg << "\n" << kUsage;
      exit_code = 2;
      return std::nullopt;
    }
  }
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto args = parseArguments(argc, argv, exit_code);
  if (!args) return exit_code;

  vergence::Config config;
  try {
    if (!args->config_path.empty()) config = vergence::loadConfigFile(args->config_path);
    if (args->bind) config.http.bind = *args->bind;
    if (args->port) config.http.port = *args->port;
    vergence::validateConfig(config);
  } catch (const vergence::ConfigError& e) {
    std::cerr << "vergence-server: " << e.what() << "\n";
    return 2;
  }
  if (args->check_only) {
    // --bind comes from the command line and may hold any bytes: replaced, never thrown on.
    std::cout << vergence::configToJson(config).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  }

  // Blocked before any thread starts, so every thread inherits the mask and only sigwait sees them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  try {
    vergence::app::Application app(config);
    app.start();
    std::cout << "vergence-server: listening on " << app.url() << std::endl;
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    std::cout << "vergence-server: " << (signal_number == SIGINT ? "SIGINT" : "SIGTERM") << ", stopping" << std::endl;
    app.stop();
  } catch (const std::exception& e) {
    std::cerr << "vergence-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
