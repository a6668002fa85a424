// Wiring of the simulated rig: clock, servos with the profile's deadband, renderer with the
// profile's FoV, cameras that see the physical angles, and the ground truth for /api/sim.
#include "vergence/build_paths.hpp"
#include "vergence/sim/simulated_rig.hpp"

#include <filesystem>
#include <stdexcept>

#include "vergence/geometry/joint_mapping.hpp"

namespace vergence::sim {

namespace {

std::string cascadePath(const DetectorConfig& detector) {
  if (detector.cascade.find('/') != std::string::npos) return detector.cascade;
  return std::string(VERGENCE_CASCADE_DIR) + "/" + detector.cascade;
}

FaceBillboard makeFace(const Config& config) {
  const std::string path = faceImagePath(config.sim);
  if (std::filesystem::path(path).filename() == "astronaut-head.png") {
    return FaceBillboard::astronautHead(path, config.sim.face_width_mm);
  }
  const cv::Mat photo = FaceBillboard::readFaceImage(path);
  return FaceBillboard(photo, FaceBillboard::measureAnchor(photo, cascadePath(config.detector)),
                       config.sim.face_width_mm);
}

std::shared_ptr<const SceneRenderer> makeRenderer(const Config& config,
                                                  const ErrorProfile& profile) {
  const CamerasConfig& c = config.cameras;
  return std::make_shared<const SceneRenderer>(
      Scene::room(config.sim.seed), makeFace(config), config.rig.baseline_mm,
      std::array{profile.trueCamera(c, geometry::Eye::Left), profile.trueCamera(c, geometry::Eye::Right)},
      profile.trueOpticalCentreAheadMm(config.rig), ChessboardTarget(config.sim.chessboard));
}

// The Maestro's channels from the joints, with the deadband the profile says the horns have
// and the limits stored in the Maestro's settings.
std::vector<ServoPhysicsParams> channelPhysics(const Config& config, const ErrorProfile& profile) {
  const ServosConfig& servos = config.servos;
  std::vector<ServoPhysicsParams> channels = SimulatedServoController::channelParams(servos);
  for (Joint joint : kAllJoints) {
    ServoPhysicsParams& channel = channels[static_cast<std::size_t>(servos.joint(joint).channel)];
    channel.deadband_qus = profile.deadband_qus[static_cast<int>(joint)];
    channel.min_qus = config.sim.maestro_limits[static_cast<int>(joint)].min_qus;
    channel.max_qus = config.sim.maestro_limits[static_cast<int>(joint)].max_qus;
  }
  return channels;
}

}  // namespace

std::string faceImagePath(const SimConfig& sim) {
  if (!sim.face_image.empty()) return sim.face_image;
  return (std::filesystem::path(VERGENCE_SOURCE_WEB_DIR).parent_path() /
          "tests/data/astronaut-head.png")
      .string();
}

SimulatedRig::SimulatedRig(const Config& config)
    : config_(config), profile_(ErrorProfile::fromConfig(config)) {
  if (!(config.cameras.fps > 0)) throw std::invalid_argument("cameras.fps: must be positive");
  if (config.cameras.width <= 0 || config.cameras.height <= 0) {
    throw std::invalid_argument("cameras.width, cameras.height: must be positive");
  }
  if (config.sim.realtime) {
    steady_clock_ = std::make_unique<rig::SteadyClock>();
    clock_ = steady_clock_.get();
  } else {
    simulated_clock_ = std::make_unique<rig::SimulatedClock>();
    clock_ = simulated_clock_.get();
  }
  auto servos = std::make_unique<SimulatedServoController>(config.servos, *clock_,
                                                            channelPhysics(config, profile_));
  servos_ = servos.get();
  // Stepped, the writer works on the loop's thread: the simulated clock stands still while a
  // command is written, as if the serial line were infinitely fast, and the run repeats.
  rig::ServoWriterOptions writer;
  writer.threaded = !stepped();
  writer.watchdog_s = stepped() ? 0.0 : rig::ServoWriter::watchdogLimitS(config.cameras.fps);
  writer_ = std::make_unique<rig::ServoWriter>(std::move(servos), config.servos, *clock_, writer);
  target_ = std::make_unique<TargetMotion>(config.sim.target, config.sim.seed, clock_->now());
  renderer_ = makeRenderer(config, profile_);
  SimulatedCameraSettings settings;
  settings.fps = config.cameras.fps;
  settings.blur_sigma = profile_.blur_sigma;
  settings.noise_sigma = profile_.noise_sigma;
  settings.latency_s = profile_.latency_ms / 1000.0 + profile_.latency_frames / config.cameras.fps;
  settings.stamp_exposure = config.sim.stamp_exposure;
  settings.seed = config.sim.seed;
  settings.configured_latency_s = {rig::configuredLatencyS(config.cameras, 0),
                                   rig::configuredLatencyS(config.cameras, 1)};
  const auto world = [this](double time_s) {
    return WorldState{physicalAngles(time_s), target_->view(time_s)};
  };
  cameras_ = std::make_unique<SimulatedStereoCamera>(settings, renderer_, world, *clock_,
                                                     simulated_clock_.get());
  if (!config.sim.maestro_pty.empty()) {
    pty_ = std::make_unique<MaestroPty>(servos_->maestro(), config.sim.maestro_pty, "sim.maestro_pty");
  }
}

SimulatedRig::~SimulatedRig() {
  pty_.reset();  // no more bytes from another program
  cameras_.reset();  // stop rendering before anything it reads goes
  writer_.reset();
}

geometry::HeadAngles SimulatedRig::physicalAngles(double time_s) const {
  std::array<double, 4> horns{};
  for (Joint joint : kAllJoints) {
    horns[static_cast<int>(joint)] =
        servos_->maestro().hornPositionAt(config_.servos.joint(joint).channel, time_s);
  }
  return profile_.physicalAngles(config_.servos, horns);
}

geometry::HeadAngles SimulatedRig::commandedAngles() const {
  const auto angle = [&](Joint joint) {
    const JointConfig& j = config_.servos.joint(joint);
    const int pulse = servos_->maestro().pulsePosition(j.channel);
    // Pulses off command no angle; report the joint as at neutral rather than a wild number.
    return pulse == 0 ? 0.0 : geometry::positionToAngle(j, pulse);
  };
  return {angle(Joint::Pan), angle(Joint::Tilt), angle(Joint::Left), angle(Joint::Right)};
}

rig::SimulationState SimulatedRig::simulationState() const {
  rig::SimulationState state;
  state.time_s = clock_->now();
  const TargetView target = target_->view(state.time_s);
  state.target_mm = target.position_mm;
  state.show = target.show == SimTargetShow::Chessboard ? "chessboard" : "face";
  state.orientation_deg = target.orientation_deg;
  state.physical = physicalAngles(state.time_s);
  state.commanded = commandedAngles();
  state.true_depth_mm = renderer_->head().depthOf(state.physical, state.target_mm);
  for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
    state.target_px[static_cast<int>(eye)] = renderer_->project(state.physical, eye, state.target_mm);
  }
  state.motion = TargetMotion::motionName(target_->config().motion);
  state.profile = profile_.name;
  return state;
}

void SimulatedRig::placeTarget(const cv::Vec3d& position_mm) {
  target_->place(position_mm);
}

void SimulatedRig::setTargetMotion(const SimTargetConfig& motion) {
  target_->setMotion(motion, clock_->now());
}

std::unique_ptr<SimulatedRig> makeSimulatedRig(const Config& config) {
  return std::make_unique<SimulatedRig>(config);
}

}  // namespace vergence::sim
