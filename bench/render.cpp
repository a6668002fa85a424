// What the simulated camera costs per frame at 640x480: one eye's render with and without the
// room and the face, the seed-like sensor effects, and a stereo pair, against a plain copy of
// a frame in the same run (the ratios are what to compare between machines).
#include "vergence/build_paths.hpp"
#include <chrono>
#include <cstdio>
#include <functional>

#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/sensor_effects.hpp"
#include "vergence/sim/simulated_rig.hpp"

using namespace vergence;

namespace {

// Mean milliseconds per call, repeating for at least `seconds`.
double msPerCall(const std::function<void()>& work, double seconds = 1.5) {
  using clock = std::chrono::steady_clock;
  work();  // warm up caches and OpenCV's pool
  const auto start = clock::now();
  int calls = 0;
  while (std::chrono::duration<double>(clock::now() - start).count() < seconds) {
    work();
    ++calls;
  }
  return std::chrono::duration<double, std::milli>(clock::now() - start).count() / calls;
}

}  // namespace

int main() {
  Config config;
  config.servos = defaultServos();
  config.sim.realtime = false;
  config.sim.face_image = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
  const geometry::CameraModel camera = geometry::CameraModel::fromFov(640, 480, 75);
  const sim::FaceBillboard face = sim::FaceBillboard::astronautHead(config.sim.face_image, 150);

  const double room_ms = msPerCall([] { sim::Scene::room(1); }, 3.0);
  const sim::SceneRenderer full(sim::Scene::room(1), face, 100, {camera, camera});
  const sim::SceneRenderer face_only(sim::Scene::empty(), face, 100, {camera, camera});
  const geometry::HeadKinematics head(100);
  const cv::Vec3d target(60, -30, 700), behind(0, 0, -1000);
  const geometry::HeadAngles angles = *head.lookAt(target);

  const cv::Mat frame = full.render(angles, geometry::Eye::Left, target);
  cv::Mat sink;
  const double copy_ms = msPerCall([&] { sink = frame.clone(); });
  const double face_ms =
      msPerCall([&] { sink = face_only.render(angles, geometry::Eye::Left, target); });
  const double room_only_ms =
      msPerCall([&] { sink = full.render(angles, geometry::Eye::Left, behind); });
  const double full_ms =
      msPerCall([&] { sink = full.render(angles, geometry::Eye::Left, target); });
  std::uint64_t n = 0;
  const sim::SensorEffects sensor({640, 480}, 0.7, 2.0, 1);
  const double sensor_ms = msPerCall([&] {
    sink = full.render(angles, geometry::Eye::Left, target);
    sensor.apply(sink, ++n, 0);
  });
  config.sim.profile = "seed-like";
  auto rig = sim::makeSimulatedRig(config);
  rig->placeTarget(target);
  const double pair_ms = msPerCall([&] { rig->simulatedCameras().renderAt(0, ++n); });

  std::printf(
      "render bench, 640x480 BGR, one eye unless noted (ms per frame; ratio to a frame copy)\n");
  std::printf("  baseline: cv::Mat clone           %8.3f ms   1.0\n", copy_ms);
  const auto row = [&](const char* name, double ms) {
    std::printf("  %-33s %8.3f ms  %6.1f\n", name, ms, ms / copy_ms);
  };
  row("face billboard only", face_ms);
  row("room only (face out of view)", room_only_ms);
  row("room and face", full_ms);
  row("room, face, blur 0.7 + noise 2", sensor_ms);
  row("stereo pair, seed-like (2 eyes)", pair_ms);
  std::printf("  room vs face only: %.1fx; sensor effects add %.0f %%; pair vs one eye %.2fx\n",
              full_ms / face_ms, 100 * (sensor_ms - full_ms) / full_ms, pair_ms / sensor_ms);
  std::printf("  building the room's textures (once per rig): %.1f ms\n", room_ms);
  return 0;
}
