// vergence-server: arguments, configuration, wiring, signals; nothing else.
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "vergence/config/config_loader.hpp"

int main(int argc, char** argv) {
  std::string config_path;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (arg == "--check-config") {
      check_only = true;
    } else {
      std::cerr << "vergence-server: unknown argument " << arg << "\n";
      return 2;
    }
  }
  try {
    const vergence::Config config = config_path.empty() ? vergence::Config{}
                                                        : vergence::loadConfigFile(config_path);
    if (check_only) {
      std::cout << vergence::configToJson(config).dump(2) << "\n";
      return 0;
    }
  } catch (const vergence::ConfigError& e) {
    std::cerr << "vergence-server: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "vergence-server: the server is not wired yet\n";
  return 1;
}
