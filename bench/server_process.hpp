// Benchmarks' helper: runs the real vergence-server as a child process on a free loopback port
// (simulated rig in real time), reads its CPU time from /proc and its counters from the API.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace vergence::bench {

inline std::string defaultServerPath(const char* argv0) {
  const auto here = std::filesystem::absolute(argv0).parent_path();
  for (const auto& candidate : {here / "../vergence-server", here / "vergence-server"}) {
    if (std::filesystem::exists(candidate)) return std::filesystem::canonical(candidate).string();
  }
  return "vergence-server";
}

class ServerProcess {
 public:
  // Writes the config, starts the server with --port 0 and waits for its port and first frame.
  ServerProcess(const std::string& binary, const nlohmann::json& config) {
    dir_ = std::filesystem::temp_directory_path() / ("vergence-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const auto config_path = dir_ / "config.json";
    std::ofstream(config_path) << config.dump(2);
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      ::execl(binary.c_str(), binary.c_str(), "--config", config_path.c_str(), "--port", "0", nullptr);
      std::perror("exec vergence-server");
      ::_exit(127);
    }
    ::close(out[1]);
    std::string text;
    char buffer[256];
    while (port_ == 0) {
      const ssize_t n = ::read(out[0], buffer, sizeof buffer);
      if (n <= 0) throw std::runtime_error("the server exited before listening");
      text.append(buffer, static_cast<std::size_t>(n));
      if (const auto at = text.find("127.0.0.1:"); at != std::string::npos && text.find('\n', at) != std::string::npos) {
        port_ = std::stoi(text.substr(at + 10));
      }
    }
    ::close(out[0]);
    for (int i = 0; i < 300 && status().value("frame", 0) < 5; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }

  // User + system CPU seconds the server process has used so far.
  double cpuSeconds() const {
    std::ifstream stat("/proc/" + std::to_string(pid_) + "/stat");
    std::string content((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(content.substr(content.rfind(')') + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {
      if (i == 14) utime = std::stod(field);
      if (i == 15) stime = std::stod(field);
    }
    return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
  }

  nlohmann::json status() const {
    httplib::Client client("127.0.0.1", port_);
    const auto res = client.Get("/api/status");
    if (!res || res->status != 200) return nlohmann::json::object();
    return nlohmann::json::parse(res->body, nullptr, false);
  }

  // One counter or gauge from /metrics (0 when absent).
  double metric(const std::string& name) const {
    httplib::Client client("127.0.0.1", port_);
    const auto res = client.Get("/metrics");
    if (!res) return 0;
    std::istringstream lines(res->body);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
    }
    return 0;
  }

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  int port_ = 0;
};

// The simulated rig in real time, as the benchmarks run it.
inline nlohmann::json benchConfig(int width, int height, double fps) {
  return {{"http", {{"bind", "127.0.0.1"}, {"port", 0}, {"max_stream_clients", 64}}},
          {"cameras", {{"left", "sim"}, {"right", "sim"}, {"width", width}, {"height", height}, {"fps", fps}}},
          {"servos", {{"device", "sim"}}},
          {"control", {{"mode", "geometric"}}},
          {"sim", {{"realtime", true}, {"target", {{"motion", "circle"}, {"position_mm", {0, 0, 700}}, {"speed_mm_s", 80}}}}}};
}

}  // namespace vergence::bench
