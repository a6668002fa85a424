// The status and the health report (see status_documents.hpp).
#include "vergence/api/status_documents.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

namespace vergence::api {
namespace {

using nlohmann::json;

enum class Level { Ok = 0, Degraded = 1, Down = 2 };
const char* levelName(Level level) {
  return level == Level::Ok ? "ok" : level == Level::Degraded ? "degraded" : "down";
}

struct Check {
  Level level = Level::Ok;
  std::vector<std::string> reasons;
  void add(Level at, std::string reason) {
    level = std::max(level, at);
    reasons.push_back(std::move(reason));
  }
  json toJson() const { return {{"state", levelName(level)}, {"reasons", reasons}}; }
};

Check cameraCheck(const rig::StereoCameraStatus& cameras) {
  Check check;
  const int down = (cameras.left.ok ? 0 : 1) + (cameras.right.ok ? 0 : 1);
  for (const auto& [name, camera] :
       {std::pair{"left", &cameras.left}, std::pair{"right", &cameras.right}}) {
    if (!camera->ok) {
      check.add(down == 2 ? Level::Down : Level::Degraded,
                std::string(name) + " camera (" + camera->source +
                    "): " + (camera->error.empty() ? "no frames" : camera->error));
    }
  }
  return check;
}

Check servoCheck(const loop::LoopStatus& status) {
  const rig::ServoControllerStatus& servos = status.servo_controller;
  Check check;
  if (!servos.connected && !servos.dry_run) {
    check.add(Level::Degraded, "servos (" + servos.device +
                                   "): " + (servos.error.empty() ? "not connected" : servos.error));
  }
  if (servos.error_bits != 0) {
    std::ostringstream reason;
    reason << "servos: " << servos.errors_description << " (Get Errors 0x" << std::hex
           << servos.error_bits << ")";
    check.add(Level::Degraded, reason.str());
  }
  for (const loop::StoredLimit& l : status.stored_limits) {
    const std::string side = l.upper ? "max" : "min";
    check.add(
        Level::Degraded,
        std::string("servos: the Maestro clamps ") + jointName(l.joint) + " (channel " +
            std::to_string(l.channel) + ") at " + std::to_string(l.limit_qus) +
            " qus, its stored " + side + "imum; servos.joints." + jointName(l.joint) + "." + side +
            "_qus is " + std::to_string(l.configured_qus) +
            " (widen the channel's range in the Maestro's settings, or narrow the configuration)");
  }
  if (servos.writer_failures > 0 && !servos.writer_last_failure.empty()) {
    check.add(Level::Degraded, "servos: the writer thread failed " +
                                   std::to_string(servos.writer_failures) +
                                   " times, last: " + servos.writer_last_failure);
  }
  return check;
}

// A failure is news for this long after the loop started again.
constexpr double kRecentFailureS = 60;

Check loopCheck(const loop::LoopStatus& status, double camera_fps, bool have_frame) {
  Check check;
  const rig::ServoControllerStatus& servos = status.servo_controller;
  if (servos.watchdog_tripped) {
    std::ostringstream reason;
    reason << "loop: no cycle completed for " << servos.loop_silent_s << " s (watchdog limit "
           << servos.watchdog_limit_s << " s): the head is held where it was";
    check.add(Level::Down, reason.str());
  }
  if (status.restarting) {
    check.add(Level::Down,
              "loop: failed, the head stopped (servos.on_exit), restarting after a backoff: " +
                  status.last_loop_failure);
  } else if (status.loop_failures > 0 && status.last_loop_failure_age_s < kRecentFailureS) {
    std::ostringstream reason;
    reason << "loop: restarted " << static_cast<int>(status.last_loop_failure_age_s)
           << " s ago after a failure (" << status.loop_failures
           << " so far): " << status.last_loop_failure;
    check.add(Level::Degraded, reason.str());
  }
  if (!have_frame) check.add(Level::Down, "loop: no frame processed yet");
  if (have_frame && status.loop_hz < 0.5 * camera_fps) {
    std::ostringstream reason;
    reason << "loop: " << status.loop_hz << " Hz, under half the cameras' " << camera_fps << " fps";
    check.add(status.loop_hz <= 0 ? Level::Down : Level::Degraded, reason.str());
  }
  return check;
}

// The HTTP server's own troubles. They do not change the state: a failed request or a refused
// connection says nothing about the head, and the server goes on; they are counted here.
json httpJson(const RequestCounters& requests) {
  const std::string last = requests.lastFailure();
  return {{"state", levelName(Level::Ok)},
          {"reasons", json::array()},
          {"handler_failures", requests.handlerFailures()},
          {"last_failure", last.empty() ? json(nullptr) : json(last)},
          {"refused_busy", requests.refusedBusyCount()},
          {"rate_limited", requests.rateLimitedCount()},
          {"access_refused", requests.accessRefusedCount()}};
}

}  // namespace

json statusJson(const Services& services) {
  json status = loop::toJson(services.loop.status());
  if (!status.contains("modes")) status["modes"] = loop::ControlLoop::modes();
  return status;
}

HealthReport healthReport(Services& services) {
  const loop::LoopStatus status = services.loop.status();
  const Check cameras = cameraCheck(status.cameras);
  const Check servos = servoCheck(status);
  const Check loop =
      loopCheck(status, services.config.get().cameras.fps, services.hub.latest() != nullptr);
  const Level overall = std::max({cameras.level, servos.level, loop.level});
  std::vector<std::string> reasons;
  for (const Check* c : {&cameras, &servos, &loop})
    reasons.insert(reasons.end(), c->reasons.begin(), c->reasons.end());
  return {{{"state", levelName(overall)},
           {"reasons", reasons},
           {"checks",
            {{"cameras", cameras.toJson()},
             {"servos", servos.toJson()},
             {"loop", loop.toJson()},
             {"http", httpJson(services.requests)}}}},
          overall == Level::Down};
}

}  // namespace vergence::api
