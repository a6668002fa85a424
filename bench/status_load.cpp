// Benchmark (issue 10, "Load and soak"): wrk against GET /api/status for 30 s while 50 MJPEG
// clients (half on each eye) stay attached, on the real-time 30 fps simulated rig. Three phases
// on one server: idle (the baseline), the streams alone, the streams plus wrk. Reports wrk's
// requests/s, latency percentiles and errors (socket errors and non-2xx, from wrk and from the
// server's own counters), the loop rate of each phase against the idle one, and each stream
// client's frame rate. Passes with no error, no stream ended early and a loop rate drop under
// 10 % under load. 127.0.0.1 only; wrk (Debian's package) runs as a child process.
// Usage: bench_status_load [--server PATH] [--wrk PATH] [--seconds N] [--clients N]
//                          [--connections N] [--threads N]
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "mjpeg_reader.hpp"
#include "server_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using vergence::bench::MjpegReader;
using vergence::bench::ServerProcess;

// wrk's own summary, printed by its Lua `done` hook as key=value lines: no parsing of its
// human-readable units (us, ms, s), and no per-response Lua, which would slow wrk down.
constexpr const char* kWrkReport = R"(done = function(summary, latency, requests)
  io.write(string.format("wrk:requests=%d\n", summary.requests))
  io.write(string.format("wrk:duration_us=%d\n", summary.duration))
  io.write(string.format("wrk:errors_connect=%d\n", summary.errors.connect))
  io.write(string.format("wrk:errors_read=%d\n", summary.errors.read))
  io.write(string.format("wrk:errors_write=%d\n", summary.errors.write))
  io.write(string.format("wrk:errors_timeout=%d\n", summary.errors.timeout))
  io.write(string.format("wrk:errors_status=%d\n", summary.errors.status))
  for _, p in pairs({50, 75, 90, 99, 99.9}) do
    io.write(string.format("wrk:latency_p%g_us=%d\n", p, latency:percentile(p)))
  end
  io.write(string.format("wrk:latency_max_us=%d\n", latency.max))
end
)";

struct WrkResult {
  bool ran = false;
  std::map<std::string, double> values;  // the `wrk:` lines
  double get(const std::string& key) const {
    const auto it = values.find(key);
    return it == values.end() ? 0 : it->second;
  }
  double socketErrors() const {
    return get("errors_connect") + get("errors_read") + get("errors_write") + get("errors_timeout");
  }
};

WrkResult runWrk(const std::string& wrk, const std::string& script, int port, double seconds, int threads,
                 int connections) {
  const std::string command = wrk + " --latency -t" + std::to_string(threads) + " -c" + std::to_string(connections) +
                              " -d" + std::to_string(static_cast<int>(seconds)) + "s -s " + script +
                              " http://127.0.0.1:" + std::to_string(port) + "/api/status 2>&1";
  WrkResult result;
  FILE* out = ::popen(command.c_str(), "r");
  if (out == nullptr) return result;
  char line[512];
  while (std::fgets(line, sizeof line, out) != nullptr) {
    const std::string text(line);
    if (text.rfind("wrk:", 0) == 0) {
      const auto equals = text.find('=');
      result.values[text.substr(4, equals - 4)] = std::stod(text.substr(equals + 1));
    } else {
      std::fputs(("  | " + text).c_str(), stdout);  // wrk's own report, for the record
    }
  }
  const int status = ::pclose(out);
  result.ran = WIFEXITED(status) && WEXITSTATUS(status) == 0 && result.values.count("requests") > 0;
  return result;
}

// HTTP answers the server counted, by status code (vergence_http_requests_total{code="..."}).
std::map<int, double> answersByCode(const ServerProcess& server) {
  httplib::Client client("127.0.0.1", server.port());
  const auto res = client.Get("/metrics");
  std::map<int, double> counts;
  if (!res) return counts;
  std::istringstream lines(res->body);
  const std::string prefix = "vergence_http_requests_total{code=\"";
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    const int code = std::stoi(line.substr(prefix.size()));
    counts[code] = std::stod(line.substr(line.find("} ") + 2));
  }
  return counts;
}

// The loop's rate: every cycle publishes its frame to the hub, measured or not. (The contract's
// `frame`, vergence_frames_total, counts only measured frames: it slows down whenever the servos
// settle, which is the controller's doing, not the load's.)
constexpr const char* kCycles = "vergence_hub_frames_total";

struct Phase {
  std::string name;
  double seconds = 0;
  double loop_hz = 0;
  double dropped = 0;  // camera frames the loop did not take in time
  double cpu_per_s = 0;
  double min_fps = 0, mean_fps = 0;
};

// Measures the loop rate, the server's CPU and the readers' frame rates while `during` runs.
template <typename During>
Phase measure(const std::string& name, const ServerProcess& server, std::vector<std::unique_ptr<MjpegReader>>& readers,
              During during) {
  for (auto& reader : readers) reader->resetCount();
  const double frames0 = server.metric(kCycles);
  const double dropped0 = server.metric("vergence_frames_dropped_total");
  const double cpu0 = server.cpuSeconds();
  const auto t0 = Clock::now();
  during();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  Phase phase{name, elapsed, (server.metric(kCycles) - frames0) / elapsed,
              server.metric("vergence_frames_dropped_total") - dropped0, (server.cpuSeconds() - cpu0) / elapsed};
  if (!readers.empty()) {
    phase.min_fps = 1e9;
    for (const auto& reader : readers) {
      const double fps = static_cast<double>(reader->parts()) / elapsed;
      phase.min_fps = std::min(phase.min_fps, fps);
      phase.mean_fps += fps / static_cast<double>(readers.size());
    }
  }
  return phase;
}

void sleepFor(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

}  // namespace

int main(int argc, char** argv) {
  std::string server_path = vergence::bench::defaultServerPath(argv[0]);
  std::string wrk = "wrk";
  double seconds = 30, baseline_seconds = 10;
  int clients = 50, connections = 16, threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--server") server_path = argv[i + 1];
    if (arg == "--wrk") wrk = argv[i + 1];
    if (arg == "--seconds") seconds = std::stod(argv[i + 1]);
    if (arg == "--clients") clients = std::stoi(argv[i + 1]);
    if (arg == "--connections") connections = std::stoi(argv[i + 1]);
    if (arg == "--threads") threads = std::stoi(argv[i + 1]);
  }
  if (std::system(("command -v " + wrk + " >/dev/null 2>&1").c_str()) != 0) {
    std::fprintf(stderr, "bench_status_load: %s not found (Debian package wrk, scripts/install-deps.sh)\n", wrk.c_str());
    return 1;
  }
  // The default stream cap (http.max_stream_clients, 64) already admits 50; the bench's config
  // names it so that a lower default would show here as a refusal, not as fewer clients.
  nlohmann::json config = vergence::bench::benchConfig(640, 480, 30);
  config["http"]["max_stream_clients"] = std::max(64, clients);
  ServerProcess server(server_path, config);
  const auto script = std::filesystem::temp_directory_path() / ("vergence-wrk-" + std::to_string(::getpid()) + ".lua");
  std::ofstream(script) << kWrkReport;
  sleepFor(2);

  std::vector<std::unique_ptr<MjpegReader>> readers;
  const Phase idle = measure("idle", server, readers, [&] { sleepFor(baseline_seconds); });

  std::atomic<bool> stop{false};
  for (int i = 0; i < clients; ++i) {
    readers.push_back(std::make_unique<MjpegReader>(server.port(), i % 2 == 0 ? "/stream/left.mjpg" : "/stream/right.mjpg", stop));
  }
  sleepFor(2);  // every client connected and streaming
  const Phase streams = measure("streams", server, readers, [&] { sleepFor(baseline_seconds); });

  const auto codes0 = answersByCode(server);
  WrkResult wrk_result;
  const Phase loaded = measure("streams+wrk", server, readers, [&] {
    wrk_result = runWrk(wrk, script.string(), server.port(), seconds, threads, connections);
  });
  const auto codes1 = answersByCode(server);
  stop = true;
  const auto failed_readers = std::count_if(readers.begin(), readers.end(), [](const auto& r) { return r->failed(); });
  readers.clear();
  std::filesystem::remove(script);

  double server_non2xx = 0;  // answers the server counted during wrk's run outside 200..299
  for (const auto& [code, count] : codes1) {
    const auto before = codes0.find(code);
    if (code < 200 || code > 299) server_non2xx += count - (before == codes0.end() ? 0 : before->second);
  }

  std::printf("\n%-12s %8s %9s %8s %9s %15s %16s\n", "phase", "seconds", "loop Hz", "dropped", "cpu s/s",
              "client fps min", "client fps mean");
  for (const Phase& p : {idle, streams, loaded}) {
    std::printf("%-12s %8.1f %9.2f %8.0f %9.3f %15.2f %16.2f\n", p.name.c_str(), p.seconds, p.loop_hz, p.dropped,
                p.cpu_per_s, p.min_fps, p.mean_fps);
  }
  const double requests_per_s = wrk_result.get("requests") / (wrk_result.get("duration_us") / 1e6);
  std::printf("wrk: %d threads, %d connections, %.0f s: %.0f requests, %.0f requests/s\n", threads, connections,
              seconds, wrk_result.get("requests"), requests_per_s);
  std::printf("latency p50 %.2f ms, p75 %.2f ms, p90 %.2f ms, p99 %.2f ms, p99.9 %.2f ms, max %.2f ms\n",
              wrk_result.get("latency_p50_us") / 1e3, wrk_result.get("latency_p75_us") / 1e3,
              wrk_result.get("latency_p90_us") / 1e3, wrk_result.get("latency_p99_us") / 1e3,
              wrk_result.get("latency_p99.9_us") / 1e3, wrk_result.get("latency_max_us") / 1e3);
  const double errors = wrk_result.socketErrors() + wrk_result.get("errors_status") + server_non2xx;
  std::printf("errors: socket %.0f (connect %.0f, read %.0f, write %.0f, timeout %.0f), status >= 400 (wrk) %.0f, "
              "non-2xx (server's counters) %.0f, stream clients ended early %ld of %d\n",
              wrk_result.socketErrors(), wrk_result.get("errors_connect"), wrk_result.get("errors_read"),
              wrk_result.get("errors_write"), wrk_result.get("errors_timeout"), wrk_result.get("errors_status"),
              server_non2xx, static_cast<long>(failed_readers), clients);

  const double streams_drop = 1.0 - streams.loop_hz / idle.loop_hz;
  const double loaded_drop = 1.0 - loaded.loop_hz / idle.loop_hz;
  const bool ran_ok = wrk_result.ran, errors_ok = errors == 0 && failed_readers == 0, loop_ok = loaded_drop < 0.10;
  std::printf("loop rate with %d streams: %.2f Hz vs %.2f Hz idle (%.1f%% drop)\n", clients, streams.loop_hz,
              idle.loop_hz, 100 * streams_drop);
  std::printf("wrk ran: %s\n", ran_ok ? "PASS" : "FAIL");
  std::printf("errors: %.0f (= 0) %s\n", errors, errors_ok ? "PASS" : "FAIL");
  std::printf("loop rate under load: %.2f Hz vs %.2f Hz idle, %.1f%% drop (< 10%%) %s\n", loaded.loop_hz, idle.loop_hz,
              100 * loaded_drop, loop_ok ? "PASS" : "FAIL");
  return ran_ok && errors_ok && loop_ok ? 0 : 1;
}
