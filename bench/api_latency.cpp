// Benchmark: latency of GET /api/status under a bounded load (a fixed number of requests at a
// capped rate from a few keep-alive clients), median and p99, with the loop rate beside it,
// idle and under load, on the real-time simulated rig. 127.0.0.1 only.
// Usage: bench_api_latency [--server PATH] [--requests N] [--rate PER_S] [--clients N]
#include <algorithm>
#include <atomic>
#include <iostream>
#include <mutex>
#include <vector>

#include "server_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(index, values.size() - 1)];
}

double loopRate(const vergence::bench::ServerProcess& server, double seconds) {
  const double f0 = server.metric("vergence_frames_total");
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  return (server.metric("vergence_frames_total") - f0) / std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string server_path = vergence::bench::defaultServerPath(argv[0]);
  int total = 3000, clients = 4;
  double rate = 300;  // requests per second, all clients together
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--server") server_path = argv[i + 1];
    if (arg == "--requests") total = std::stoi(argv[i + 1]);
    if (arg == "--rate") rate = std::stod(argv[i + 1]);
    if (arg == "--clients") clients = std::stoi(argv[i + 1]);
  }
  vergence::bench::ServerProcess server(server_path, vergence::bench::benchConfig(640, 480, 30));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double idle_hz = loopRate(server, 5);

  std::mutex mutex;
  std::vector<double> latencies_ms;
  std::atomic<int> failures{0};
  const double f0 = server.metric("vergence_frames_total");
  const auto t0 = Clock::now();
  {
    std::vector<std::jthread> threads;
    const int per_client = total / clients;
    const auto interval = std::chrono::duration<double>(clients / rate);
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&, per_client] {
        httplib::Client client("127.0.0.1", server.port());
        client.set_keep_alive(true);
        std::vector<double> mine;
        auto next = Clock::now();
        for (int i = 0; i < per_client; ++i) {
          std::this_thread::sleep_until(next);
          next += std::chrono::duration_cast<Clock::duration>(interval);
          const auto start = Clock::now();
          const auto res = client.Get("/api/status");
          if (!res || res->status != 200) {
            failures.fetch_add(1);
            continue;
          }
          mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        }
        std::lock_guard lock(mutex);
        latencies_ms.insert(latencies_ms.end(), mine.begin(), mine.end());
      });
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  const double loaded_hz = (server.metric("vergence_frames_total") - f0) / elapsed;

  std::printf("GET /api/status: %zu requests from %d clients at <= %.0f/s in %.1f s, %d failed\n",
              latencies_ms.size(), clients, rate, elapsed, failures.load());
  std::printf("latency median %.2f ms, p99 %.2f ms, max %.2f ms\n", percentile(latencies_ms, 0.5),
              percentile(latencies_ms, 0.99), percentile(latencies_ms, 1.0));
  std::printf("loop rate idle %.2f Hz, under load %.2f Hz (%.1f%% change)\n", idle_hz, loaded_hz,
              idle_hz > 0 ? 100 * (loaded_hz - idle_hz) / idle_hz : 0.0);
  return failures.load() == 0 ? 0 : 1;
}
