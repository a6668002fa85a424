// Benchmark: 1 against 50 MJPEG clients on the same stream, real-time 30 fps simulated rig.
// Reports the server's CPU time per second (ratio <= 1.5: each frame is encoded once), the
// share of frames each client got (>= 80 %) and the loop rate drop (< 10 %). 127.0.0.1 only.
// Usage: bench_streams [--server PATH] [--seconds N] [--clients N]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <iostream>
#include <vector>

#include "server_process.hpp"

namespace {

using vergence::bench::ServerProcess;

// Reads one MJPEG stream with a raw socket and counts whole parts; stops when told.
class StreamClient {
 public:
  StreamClient(int port, const std::string& path, const std::atomic<bool>& stop)
      : thread_([this, port, path, &stop] { run(port, path, stop); }) {}
  std::uint64_t parts() const { return parts_.load(); }
  void resetCount() { parts_ = 0; }
  bool failed() const { return failed_.load(); }

 private:
  void run(int port, const std::string& path, const std::atomic<bool>& stop) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      failed_ = true;
      ::close(fd);
      return;
    }
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    ::send(fd, request.data(), request.size(), 0);
    std::string buffer;
    std::vector<char> chunk(1 << 16);
    while (!stop.load()) {
      const ssize_t n = ::recv(fd, chunk.data(), chunk.size(), 0);
      if (n == 0) break;
      if (n < 0) continue;  // timeout: look at `stop` again
      buffer.append(chunk.data(), static_cast<std::size_t>(n));
      countParts(buffer);
    }
    ::close(fd);
  }

  void countParts(std::string& buffer) {
    for (;;) {
      const auto length_at = buffer.find("Content-Length: ", 0);
      const auto headers_end = buffer.find("\r\n\r\n", length_at == std::string::npos ? 0 : length_at);
      if (length_at == std::string::npos || headers_end == std::string::npos) return;
      if (!seen_response_headers_) {  // the HTTP response's own headers, not a part
        seen_response_headers_ = true;
        buffer.erase(0, buffer.find("\r\n\r\n") + 4);
        continue;
      }
      const std::size_t length = std::stoul(buffer.substr(length_at + 16));
      const std::size_t part_end = headers_end + 4 + length + 2;
      if (buffer.size() < part_end) return;
      buffer.erase(0, part_end);
      parts_.fetch_add(1);
    }
  }

  std::atomic<std::uint64_t> parts_{0};
  std::atomic<bool> failed_{false};
  bool seen_response_headers_ = false;
  std::jthread thread_;
};

struct Phase {
  int clients = 0;
  double cpu_per_s = 0;
  double loop_hz = 0;
  double published_hz = 0;
  double min_share = 0, mean_share = 0;
};

Phase runPhase(const ServerProcess& server, int clients, double seconds) {
  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<StreamClient>> readers;
  for (int i = 0; i < clients; ++i) {
    readers.push_back(std::make_unique<StreamClient>(server.port(), "/stream/left.mjpg?quality=80", stop));
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // everyone connected and streaming
  for (auto& r : readers) r->resetCount();
  const double cpu0 = server.cpuSeconds();
  const double frames0 = server.metric("vergence_frames_total");
  const double published0 = server.metric("vergence_hub_frames_total");
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double published = server.metric("vergence_hub_frames_total") - published0;
  Phase phase;
  phase.clients = clients;
  phase.cpu_per_s = (server.cpuSeconds() - cpu0) / elapsed;
  phase.loop_hz = (server.metric("vergence_frames_total") - frames0) / elapsed;
  phase.published_hz = published / elapsed;
  phase.min_share = 1e9;
  for (auto& r : readers) {
    const double share = published > 0 ? static_cast<double>(r->parts()) / published : 0;
    phase.min_share = std::min(phase.min_share, share);
    phase.mean_share += share / clients;
  }
  stop = true;
  readers.clear();
  return phase;
}

}  // namespace

int main(int argc, char** argv) {
  std::string server_path = vergence::bench::defaultServerPath(argv[0]);
  double seconds = 10;
  int many = 50;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--server") server_path = argv[i + 1];
    if (arg == "--seconds") seconds = std::stod(argv[i + 1]);
    if (arg == "--clients") many = std::stoi(argv[i + 1]);
  }
  ServerProcess server(server_path, vergence::bench::benchConfig(640, 480, 30));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const Phase one = runPhase(server, 1, seconds);
  const Phase lots = runPhase(server, many, seconds);

  std::printf("%-8s %12s %10s %13s %11s %11s\n", "clients", "cpu s/s", "loop Hz", "published/s", "min share", "mean share");
  for (const Phase& p : {one, lots}) {
    std::printf("%-8d %12.3f %10.2f %13.2f %10.1f%% %10.1f%%\n", p.clients, p.cpu_per_s, p.loop_hz, p.published_hz,
                100 * p.min_share, 100 * p.mean_share);
  }
  const double cpu_ratio = lots.cpu_per_s / one.cpu_per_s;
  const double loop_drop = 1.0 - lots.loop_hz / one.loop_hz;
  const bool cpu_ok = cpu_ratio <= 1.5, share_ok = lots.min_share >= 0.8, loop_ok = loop_drop < 0.10;
  std::printf("cpu ratio %d/1: %.2fx (<= 1.5x) %s\n", many, cpu_ratio, cpu_ok ? "PASS" : "FAIL");
  std::printf("worst client share with %d: %.1f%% (>= 80%%) %s\n", many, 100 * lots.min_share, share_ok ? "PASS" : "FAIL");
  std::printf("loop rate drop: %.1f%% (< 10%%) %s\n", 100 * loop_drop, loop_ok ? "PASS" : "FAIL");
  return cpu_ok && share_ok && loop_ok ? 0 : 1;
}
