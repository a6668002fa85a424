// The /api/status document: the contract's fields first, then the extensions.
#include "vergence/loop/loop_status.hpp"

#include <nlohmann/json.hpp>

#include "vergence/config/config.hpp"

namespace vergence::loop {

namespace {

template <typename T>
nlohmann::json orNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json faceJson(const std::optional<FaceBox>& face) {
  if (!face) return nullptr;
  return {{"x", face->box.x},           {"y", face->box.y},
          {"w", face->box.width},       {"h", face->box.height},
          {"cx", face->centre.x},       {"cy", face->centre.y},
          {"tracked", face->tracked},   {"detect_ms", face->detect_ms}};
}

nlohmann::json cameraJson(const rig::CameraState& c) {
  return {{"source", c.source},
          {"ok", c.ok},
          {"error", c.error},
          {"fps", c.fps},
          {"frames", c.frames},
          {"dropped", c.dropped},
          {"reopen_attempts", c.reopen_attempts},
          {"timestamp_source", rig::timestampSourceName(c.timestamp_source)},
          {"timestamp_detail", c.timestamp_detail},
          {"latency_ms", c.latency_s ? nlohmann::json(1000.0 * *c.latency_s) : nlohmann::json(nullptr)},
          {"latency_origin", rig::latencyOriginName(c.latency_origin)},
          {"timing_uncertainty_ms", 1000.0 * c.timing_uncertainty_s},
          {"thread_failures", c.thread_failures},
          {"last_failure", c.last_failure}};
}

nlohmann::json latencyLearningJson(const LatencyLearningStatus& l) {
  return {{"learning", l.learning},          {"checking", l.checking},
          {"contradicted", l.contradicted},  {"confirmed", l.confirmed},
          {"moves", l.moves},
          {"agreeing", l.agreeing},          {"low_ms", orNull(l.low_ms)},
          {"high_ms", orNull(l.high_ms)},    {"applied_ms", orNull(l.applied_ms)},
          {"replaced_configured_ms", orNull(l.replaced_configured_ms)}};
}

nlohmann::json storedLimitJson(const StoredLimit& l) {
  return {{"joint", jointName(l.joint)},        {"channel", l.channel},
          {"side", l.upper ? "max" : "min"},      {"limit_qus", l.limit_qus},
          {"commanded_qus", l.commanded_qus},    {"configured_qus", l.configured_qus}};
}

nlohmann::json servoControllerJson(const rig::ServoControllerStatus& sc,
                                   const std::vector<StoredLimit>& limits) {
  nlohmann::json stored = nlohmann::json::array();
  for (const StoredLimit& l : limits) stored.push_back(storedLimitJson(l));
  return {{"device", sc.device},
          {"connected", sc.connected},
          {"dry_run", sc.dry_run},
          {"error", sc.error},
          {"commands_sent", sc.commands_sent},
          {"error_bits", sc.error_bits},
          {"errors", sc.errors},
          {"errors_description", sc.errors_description},
          {"errors_seen_bits", sc.errors_seen_bits},
          {"error_polls", sc.error_polls},
          {"reconnects", sc.reconnects},
          {"targets_handed", sc.targets_handed},
          {"targets_coalesced", sc.targets_coalesced},
          {"readbacks", sc.readbacks},
          {"writer_failures", sc.writer_failures},
          {"writer_last_failure", sc.writer_last_failure},
          {"stored_limits", stored}};
}

}  // namespace

nlohmann::json toJson(const LoopStatus& s) {
  nlohmann::json servos = nlohmann::json::object();
  for (Joint joint : kAllJoints) {
    const JointStatus& j = s.servos[static_cast<int>(joint)];
    servos[jointName(joint)] = {{"position_qus", j.position_qus}, {"angle_deg", j.angle_deg},
                                {"calibrated_angle_deg", j.calibrated_angle_deg},
                                {"at_limit", j.at_limit},         {"below_deadband", j.below_deadband},
                                {"moves", j.moves}};
  }
  nlohmann::json fixation = nullptr;
  if (s.fixation_mm) {
    fixation = {{"x", (*s.fixation_mm)[0]}, {"y", (*s.fixation_mm)[1]}, {"z", (*s.fixation_mm)[2]}};
  }
  const rig::ServoControllerStatus& sc = s.servo_controller;
  nlohmann::json left_camera = cameraJson(s.cameras.left), right_camera = cameraJson(s.cameras.right);
  left_camera["latency_learning"] = latencyLearningJson(s.latency_learning[0]);
  right_camera["latency_learning"] = latencyLearningJson(s.latency_learning[1]);
  return {
      {"mode", s.mode},
      {"converged", s.converged},
      {"frame", s.frame},
      {"loop_hz", s.loop_hz},
      {"depth_mm", orNull(s.depth_mm)},
      {"fixation_mm", fixation},
      {"servos", servos},
      {"faces", {{"left", faceJson(s.faces[0])}, {"right", faceJson(s.faces[1])}}},
      {"depth_sigma_mm", orNull(s.depth_sigma_mm)},
      {"seed_depth_mm", orNull(s.seed_depth_mm)},
      {"target", s.target},
      {"settling", s.settling},
      {"latency_ms", s.latency_ms},
      {"command_latency_ms", s.command_latency_ms},
      {"detect_ms", s.detect_ms},
      {"frames_skipped_settling", s.frames_skipped_settling},
      {"frames_still_check", s.frames_still_check},
      {"frames_processed", s.frames_processed},
      {"frames_moving", s.frames_moving},
      {"frames_timed_by_image", s.frames_timed_by_image},
      {"frames_received", s.frames_received},
      {"frames_dropped", s.frames_dropped},
      {"fixations", s.fixations},
      {"last_command", s.last_command},
      {"last_command_s", s.last_command_s},
      {"match_score", orNull(s.match_score)},
      {"pair_likeness", orNull(s.pair_likeness)},
      {"pairs_refused", s.pairs_refused},
      {"cameras",
       {{"left", left_camera},
        {"right", right_camera},
        {"skew_ms", 1000.0 * s.cameras.last_skew_s},
        {"simulated", s.cameras.simulated}}},
      {"servo_controller", servoControllerJson(sc, s.stored_limits)},
      {"watchdog",
       {{"limit_s", sc.watchdog_limit_s},
        {"tripped", sc.watchdog_tripped},
        {"trips", sc.watchdog_trips},
        {"loop_silent_s", sc.loop_silent_s}}},
      {"loop_failures",
       {{"count", s.loop_failures},
        {"last", s.last_loop_failure},
        {"age_s", s.last_loop_failure_age_s},
        {"restarting", s.restarting}}},
  };
}

nlohmann::json toJson(const DepthSample& sample) {
  return {{"time_s", sample.time_s},
          {"depth_mm", sample.depth_mm},
          {"sigma_mm", sample.sigma_mm},
          {"seed_depth_mm", orNull(sample.seed_depth_mm)}};
}

}  // namespace vergence::loop
