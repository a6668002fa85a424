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
#include "vergence/app/malloc_arenas.hpp"
#include "vergence/app/process_memory.hpp"
#include "vergence/app/rig_factory.hpp"
#include "vergence/config/access_token.hpp"
#include "vergence/config/config_loader.hpp"
#include "vergence/log/log.hpp"

namespace {

constexpr const char* kUsage =
    "usage: vergence-server [--config FILE] [--bind ADDR] [--port N] [--check-config] [--insecure-no-auth]\n"
    "                       [--help] [--version]\n"
    "  --config FILE       JSON configuration (default: built-in defaults, the simulated rig)\n"
    "  --bind ADDR         override http.bind\n"
    "  --port N            override http.port (0: any free port, printed at start)\n"
    "  --check-config      print the effective configuration and exit (2 when it is refused)\n"
    "  --insecure-no-auth  allow a bind beyond loopback without an access token (anyone who\n"
    "                      reaches the port can move the head)\n"
    "environment: VERGENCE_TOKEN overrides http.token and http.token_file\n";

struct Arguments {
  std::string config_path;
  std::optional<std::string> bind;
  std::optional<int> port;
  bool check_only = false;
  bool insecure_no_auth = false;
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
    } else if (arg == "--insecure-no-auth") {
      args.insecure_no_auth = true;
    } else {
      std::cerr << "vergence-server: unknown or incomplete argument " << arg << "\n" << kUsage;
      exit_code = 2;
      return std::nullopt;
    }
  }
  return args;
}

// Says where the token came from; a freshly generated one is shown this once (as Jupyter does),
// printed here and not through the log, which scrubs it.
void announceToken(const vergence::HttpConfig& http, const vergence::TokenOrigin& origin, const std::string& url) {
  using Kind = vergence::TokenOrigin::Kind;
  switch (origin.kind) {
    case Kind::None:
      std::cout << "vergence-server: no access token: anyone who reaches " << url << " can move the head" << std::endl;
      return;
    case Kind::Generated:
      std::cout << "vergence-server: generated an access token into " << origin.file
                << " (shown this once; it stays in that file):\n    " << http.token << "\n"
                << "vergence-server: open " << url << "/?token=" << http.token << std::endl;
      return;
    case Kind::File:
      std::cout << "vergence-server: access token from " << origin.file << std::endl;
      return;
    case Kind::Config:
      std::cout << "vergence-server: access token from http.token" << std::endl;
      return;
    case Kind::Environment:
      std::cout << "vergence-server: access token from VERGENCE_TOKEN" << std::endl;
      return;
  }
}

}  // namespace

int main(int argc, char** argv) {
  vergence::app::limitMallocArenas();
  int exit_code = 0;
  const auto args = parseArguments(argc, argv, exit_code);
  if (!args) return exit_code;

  vergence::Config config;
  vergence::TokenOrigin token_origin;
  try {
    if (!args->config_path.empty()) config = vergence::loadConfigFile(args->config_path);
    if (args->bind) config.http.bind = *args->bind;
    if (args->port) config.http.port = *args->port;
    vergence::validateConfig(config);
    vergence::app::checkSources(config);
    token_origin = vergence::resolveAccessToken(config, std::getenv("VERGENCE_TOKEN"), !args->check_only);
    vergence::requireTokenForNonLoopback(config.http, args->insecure_no_auth);
  } catch (const vergence::ConfigError& e) {
    std::cerr << "vergence-server: " << e.what() << "\n";
    return 2;
  }
  vergence::log::addSecret(config.http.token);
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
    announceToken(config.http, token_origin, app.url());
    // Housekeeping while waiting for the signal: the arenas' free pages go back to the kernel
    // now and then (process_memory.hpp), so that the resident size follows what is in use.
    // In a 10-minute soak without it the resident size rose in steps by 11 MB after the
    // first minute while streams and event clients came and went.
    constexpr long kReleaseEveryS = 10;
    int signal_number = -1;
    while (signal_number < 0) {
      const timespec every{kReleaseEveryS, 0};
      signal_number = sigtimedwait(&signals, nullptr, &every);
      if (signal_number < 0) vergence::app::releaseFreeMemory();
    }
    std::cout << "vergence-server: " << (signal_number == SIGINT ? "SIGINT" : "SIGTERM") << ", stopping" << std::endl;
    app.stop();
  } catch (const std::exception& e) {
    std::cerr << "vergence-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
