// Benchmark: 1 against 50 MJPEG clients on the same stream, real-time 30 fps simulated rig.
// Reports the server's CPU time per second (ratio <= 1.5: each frame is encoded once), the
// share of frames each client got (>= 80 %) and the loop rate drop (< 10 %). 127.0.0.1 only.
// Usage: bench_streams [--server PATH] [--seconds N] [--clients N]
#include <algorithm>
#include <atomic>
#include <iostream>
#include <memory>
#include <vector>

#include "mjpeg_reader.hpp"
#include "server_process.hpp"

namespace {

using vergence::bench::MjpegReader;
using vergence::bench::ServerProcess;

struct Phase {
  int clients = 0;
  double cpu_per_s = 0;
  double loop_hz = 0;
  double published_hz = 0;
  double min_share = 0, mean_share = 0;
};

Phase runPhase(const ServerProcess& server, int clients, double seconds) {
  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<MjpegReader>> readers;
  for (int i = 0; i < clients; ++i) {
    readers.push_back(std::make_unique<MjpegReader>(server.port(), "/stream/left.mjpg?quality=80", stop));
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
