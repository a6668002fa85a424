// The control loop on the simulated head tracking a figure-eight: cycles per second and time
// per cycle in stepped simulation; cycles per second, capture-to-command latency (median,
// p99: from the later eye's arrival, the server's part, and from the exposure, which adds the
// simulated eyes' rendering as a real camera adds its pipeline) and the share of frames dropped
// in real-time simulation (30 fps, two 640x480 eyes).
#include "vergence/build_paths.hpp"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "vergence/loop/control_loop.hpp"
#include "vergence/sim/simulated_rig.hpp"

using namespace vergence;

namespace {

Config benchConfig(bool realtime) {
  Config config;
  config.sim.realtime = realtime;
  config.sim.target.motion = SimMotion::FigureEight;
  config.sim.target.position_mm = {0, 0, 600};
  config.sim.target.width_mm = 300;
  config.sim.target.height_mm = 150;
  config.sim.target.speed_mm_s = 100;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  return config;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

void stepped(int cycles) {
  const Config config = benchConfig(false);
  auto rig = sim::makeSimulatedRig(config);
  loop::ControlLoop loop(config, *rig, nullptr);
  for (int i = 0; i < 30; ++i) loop.step(1.0);  // acquire first
  std::vector<double> ms;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < cycles; ++i) {
    const auto t = std::chrono::steady_clock::now();
    loop.step(1.0);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto status = loop.status();
  std::printf("stepped: %d cycles in %.2f s = %.1f cycles/s (render + detect + control), "
              "per cycle median %.1f ms, p99 %.1f ms; detection last cycle %.1f ms; "
              "frames used %llu of %llu (%llu while moving, %llu skipped settling); target %s\n",
              cycles, s, cycles / s, percentile(ms, 0.5), percentile(ms, 0.99), status.detect_ms,
              static_cast<unsigned long long>(status.frames_processed),
              static_cast<unsigned long long>(status.frames_received),
              static_cast<unsigned long long>(status.frames_moving),
              static_cast<unsigned long long>(status.frames_skipped_settling), status.target.c_str());
}

void realtime(double seconds) {
  const Config config = benchConfig(true);
  auto rig = sim::makeSimulatedRig(config);
  loop::ControlLoop loop(config, *rig, nullptr);
  loop.start();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // acquire first
  const auto first = loop.status();
  std::vector<double> latency, command_latency;
  std::uint64_t last_processed = first.frames_processed;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const auto s = loop.status();
    // latency_ms belongs to the last processed (not skipped) frame.
    if (s.frames_processed != last_processed) {
      latency.push_back(s.latency_ms);
      command_latency.push_back(s.command_latency_ms);
    }
    last_processed = s.frames_processed;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const auto last = loop.status();
  loop.stop();
  const double frames = static_cast<double>(last.frames_received - first.frames_received);
  const double moving = static_cast<double>(last.frames_moving - first.frames_moving);
  const double processed = static_cast<double>(last.frames_processed - first.frames_processed);
  const double delivered = static_cast<double>(last.cameras.left.frames - first.cameras.left.frames);
  const double dropped = static_cast<double>(last.cameras.left.dropped - first.cameras.left.dropped +
                                             last.cameras.right.dropped - first.cameras.right.dropped);
  std::printf("real time (30 fps): %.1f cycles/s (%.1f searched and controlled, %.0f %% of the "
              "frames, %.0f %% while moving) over %.0f s, "
              "loop_hz %.1f; capture (the later eye's arrival) to command median %.1f ms, "
              "p99 %.1f ms; exposure to command (the simulated eye's rendering included) "
              "median %.1f ms, p99 %.1f ms (%zu samples); frames dropped %.1f %% "
              "(%.0f of %.0f per eye); target %s\n",
              frames / seconds, processed / seconds, frames > 0 ? 100 * processed / frames : 0.0,
              frames > 0 ? 100 * moving / frames : 0.0, seconds, last.loop_hz,
              percentile(command_latency, 0.5), percentile(command_latency, 0.99),
              percentile(latency, 0.5),
              percentile(latency, 0.99), latency.size(),
              delivered > 0 ? 100.0 * dropped / (2 * delivered) : 0.0, dropped / 2, delivered,
              last.target.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 300;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10;
  stepped(cycles);
  realtime(seconds);
  return 0;
}
