// The simulated camera pair: renders both eyes from the world as it is at each exposure time
// (physical joint angles, target position), adds the sensor's blur and noise and the
// configured latency. Real time: a thread paces frames at the configured fps on the rig's
// clock. Stepped: each next() advances the simulated clock by 1/fps and renders at once.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/stereo_camera.hpp"
#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/sensor_effects.hpp"

namespace vergence::sim {

// The world as the cameras see it at one instant.
struct WorldState {
  geometry::HeadAngles physical;  // where the horns really are
  cv::Vec3d target_mm;            // the face centre, base frame
};

struct SimulatedCameraSettings {
  double fps = 30;
  double blur_sigma = 0;
  double noise_sigma = 0;
  int latency_frames = 0;  // the delivered image was exposed this many frames earlier
  unsigned seed = 1;       // noise
};

class SimulatedStereoCamera final : public rig::StereoCamera {
 public:
  using WorldAt = std::function<WorldState(double time_s)>;

  // Stepped when `stepped_clock` is given (it must be `clock`); real time otherwise, with its
  // own rendering thread started here.
  SimulatedStereoCamera(const SimulatedCameraSettings& settings,
                        std::shared_ptr<const SceneRenderer> renderer, WorldAt world,
                        const rig::Clock& clock, rig::SimulatedClock* stepped_clock);
  ~SimulatedStereoCamera() override;

  std::optional<rig::StereoFrame> next(double timeout_s) override;
  rig::StereoCameraStatus status() const override;
  int width() const override;
  int height() const override;

  // Both eyes exposed at `time_s` with sensor effects, outside any pacing or latency: for
  // tests and benchmarks. `render_index` picks the noise.
  rig::StereoFrame renderAt(double time_s, std::uint64_t render_index) const;

 private:
  rig::StereoFrame produce(double time_s);
  void publish(rig::StereoFrame frame);
  void run(const std::stop_token& stop);

  SimulatedCameraSettings settings_;
  std::shared_ptr<const SceneRenderer> renderer_;
  SensorEffects sensor_;
  WorldAt world_;
  const rig::Clock& clock_;
  rig::SimulatedClock* stepped_clock_;

  std::deque<rig::StereoFrame> in_flight_;  // latency: exposed, not yet delivered
  std::uint64_t renders_ = 0;
  std::uint64_t delivered_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<rig::StereoFrame> latest_;  // real time: newest frame, not yet taken
  rig::StereoCameraStatus status_;
  double last_delivery_s_ = -1;

  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::sim
