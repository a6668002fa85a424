// The simulated camera pair: renders both eyes from the world as it is at each exposure time
// (physical joint angles, target position), adds the sensor's blur and noise and delivers each
// frame its true latency later. Frames are stamped as a driver would (the exposure time) or,
// like a camera that gives no time, with their arrival only; either way the loop is told only
// the configured latency (cameras.latency_ms), never the truth. Real time: a thread paces
// frames at the configured fps on the rig's clock. Stepped: each next() advances the simulated
// clock by 1/fps and renders at once.
#pragma once

#include <array>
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
#include "vergence/rig/camera_timing.hpp"
#include "vergence/rig/clock.hpp"
#include "vergence/rig/stereo_camera.hpp"
#include "vergence/rig/thread_guard.hpp"
#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/sensor_effects.hpp"

namespace vergence::sim {

// The world as the cameras see it at one instant.
struct WorldState {
  geometry::HeadAngles physical;  // where the horns really are
  TargetView target;              // the target board: where, what it shows, how it is turned
};

struct SimulatedCameraSettings {
  double fps = 30;
  double blur_sigma = 0;
  double noise_sigma = 0;
  double latency_s = 0;         // truth: a frame is delivered this long after its exposure
  bool stamp_exposure = true;   // false: frames carry their arrival time only
  unsigned seed = 1;            // noise
  // What the head is told (cameras.latency_ms), per eye; it may be wrong or missing.
  std::array<std::optional<double>, 2> configured_latency_s{};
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
  void setLatencyS(int eye, std::optional<double> latency_s) override;

  // Both eyes exposed at `time_s` with sensor effects, outside any pacing or latency: for
  // tests and benchmarks. `render_index` picks the noise. Stamped exactly (Simulated).
  rig::StereoFrame renderAt(double time_s, std::uint64_t render_index) const;

 private:
  struct InFlight {
    rig::StereoFrame frame;
    double exposure_s = 0;
    double delivery_s = 0;
  };

  void expose(double time_s);
  // The newest in-flight frame due by `now_s`, stamped as delivered; older due ones are dropped.
  std::optional<rig::StereoFrame> deliverDue(double now_s);
  void stamp(rig::Frame& frame, int eye, double exposure_s, double arrival_s) const;
  void publish(rig::StereoFrame frame);
  void run(std::stop_token stop);
  void pace(std::stop_token stop);

  SimulatedCameraSettings settings_;
  std::shared_ptr<const SceneRenderer> renderer_;
  SensorEffects sensor_;
  WorldAt world_;
  const rig::Clock& clock_;
  rig::SimulatedClock* stepped_clock_;
  std::array<rig::CameraLatency, 2> latency_;

  // Touched by the producing side only (the thread in real time, next() when stepped).
  std::deque<InFlight> in_flight_;  // exposed, not yet delivered, oldest first
  std::uint64_t renders_ = 0;
  double next_exposure_s_ = -1;  // stepped: the frame clock's next tick (-1 before the first)
  std::uint64_t delivered_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<rig::StereoFrame> latest_;  // real time: newest frame, not yet taken
  rig::StereoCameraStatus status_;
  double last_delivery_s_ = -1;
  rig::FailureLog failures_{"simulated cameras"};

  std::jthread thread_;  // last: it uses everything above
};

}  // namespace vergence::sim
