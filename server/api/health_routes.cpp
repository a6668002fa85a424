// /api/health (ok / degraded / down, with the reasons) and /metrics (Prometheus text format).
#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"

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
  for (const auto& [name, camera] : {std::pair{"left", &cameras.left}, std::pair{"right", &cameras.right}}) {
    if (!camera->ok) {
      check.add(down == 2 ? Level::Down : Level::Degraded,
                std::string(name) + " camera (" + camera->source + "): " +
                    (camera->error.empty() ? "no frames" : camera->error));
    }
  }
  return check;
}

Check servoCheck(const loop::LoopStatus& status) {
  const rig::ServoControllerStatus& servos = status.servo_controller;
  Check check;
  if (!servos.connected && !servos.dry_run) {
    check.add(Level::Degraded, "servos (" + servos.device + "): " + (servos.error.empty() ? "not connected" : servos.error));
  }
  if (servos.error_bits != 0) {
    std::ostringstream reason;
    reason << "servos: " << servos.errors_description << " (Get Errors 0x" << std::hex << servos.error_bits << ")";
    check.add(Level::Degraded, reason.str());
  }
  for (const loop::StoredLimit& l : status.stored_limits) {
    const std::string side = l.upper ? "max" : "min";
    check.add(Level::Degraded,
              std::string("servos: the Maestro clamps ") + jointName(l.joint) + " (channel " + std::to_string(l.channel) +
                  ") at " + std::to_string(l.limit_qus) + " qus, its stored " + side + "imum; servos.joints." +
                  jointName(l.joint) + "." + side + "_qus is " + std::to_string(l.configured_qus) +
                  " (widen the channel's range in the Maestro's settings, or narrow the configuration)");
  }
  if (servos.writer_failures > 0 && !servos.writer_last_failure.empty()) {
    check.add(Level::Degraded, "servos: the writer thread failed " + std::to_string(servos.writer_failures) +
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
    reason << "loop: no cycle completed for " << servos.loop_silent_s << " s (watchdog limit " << servos.watchdog_limit_s
           << " s): the head is held where it was";
    check.add(Level::Down, reason.str());
  }
  if (status.restarting) {
    check.add(Level::Down, "loop: failed, the head stopped (servos.on_exit), restarting after a backoff: " +
                               status.last_loop_failure);
  } else if (status.loop_failures > 0 && status.last_loop_failure_age_s < kRecentFailureS) {
    std::ostringstream reason;
    reason << "loop: restarted " << static_cast<int>(status.last_loop_failure_age_s) << " s ago after a failure ("
           << status.loop_failures << " so far): " << status.last_loop_failure;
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

json healthJson(Services& services, Level& overall) {
  const loop::LoopStatus status = services.loop.status();
  const Check cameras = cameraCheck(status.cameras);
  const Check servos = servoCheck(status);
  const Check loop = loopCheck(status, services.config.get().cameras.fps, services.hub.latest() != nullptr);
  overall = std::max({cameras.level, servos.level, loop.level});
  std::vector<std::string> reasons;
  for (const Check* c : {&cameras, &servos, &loop}) reasons.insert(reasons.end(), c->reasons.begin(), c->reasons.end());
  return {{"state", levelName(overall)}, {"reasons", reasons},
          {"checks", {{"cameras", cameras.toJson()}, {"servos", servos.toJson()}, {"loop", loop.toJson()},
                      {"http", httpJson(services.requests)}}}};
}

void metric(std::ostringstream& out, const std::string& name, const std::string& type,
            const std::string& help, double value) {
  out << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n'
      << name << ' ' << value << '\n';
}

std::string metricsText(Services& services) {
  const loop::LoopStatus s = services.loop.status();
  const hub::HubStats hub = services.hub.stats();
  std::ostringstream out;
  out.precision(10);
  metric(out, "vergence_loop_hz", "gauge", "Control cycles per second.", s.loop_hz);
  metric(out, "vergence_frames_total", "counter", "Stereo frames processed.", double(s.frame));
  metric(out, "vergence_detect_ms", "gauge", "Face detection time of the last cycle, both eyes (ms).", s.detect_ms);
  metric(out, "vergence_latency_ms", "gauge", "Capture to servo command, last cycle (ms).", s.latency_ms);
  metric(out, "vergence_frames_dropped_total", "counter", "Frames the loop did not take in time.", double(s.frames_dropped));
  metric(out, "vergence_frames_skipped_settling_total", "counter", "Frames skipped while servos settled.", double(s.frames_skipped_settling));
  metric(out, "vergence_camera_frames_dropped_total", "counter", "Frames overwritten in the camera readers.",
         double(s.cameras.left.dropped + s.cameras.right.dropped));
  metric(out, "vergence_servo_commands_total", "counter", "Commands sent to the servo controller.", double(s.servo_controller.commands_sent));
  metric(out, "vergence_servo_reconnects_total", "counter", "Servo controller reconnects.", double(s.servo_controller.reconnects));
  metric(out, "vergence_servo_watchdog_trips_total", "counter", "Times the loop went silent and the head was held.", double(s.servo_controller.watchdog_trips));
  metric(out, "vergence_servo_targets_coalesced_total", "counter", "Targets replaced by newer ones before they were written.", double(s.servo_controller.targets_coalesced));
  metric(out, "vergence_loop_failures_total", "counter", "Failures caught at the top of the loop thread (each stopped the head and restarted the loop).", double(s.loop_failures));
  metric(out, "vergence_fixations_total", "counter", "Geometric fixations commanded.", double(s.fixations));
  metric(out, "vergence_converged", "gauge", "1 when the fixation has settled on the target.", s.converged ? 1 : 0);
  if (s.depth_mm) metric(out, "vergence_depth_mm", "gauge", "Measured depth of the fixation point (mm).", *s.depth_mm);
  metric(out, "vergence_stream_clients", "gauge", "MJPEG clients connected.", services.streams.active());
  metric(out, "vergence_stream_clients_refused_total", "counter", "MJPEG clients refused at the cap.", double(services.streams.refused()));
  metric(out, "vergence_event_clients", "gauge", "Server-Sent Events clients connected.", services.events.active());
  metric(out, "vergence_hub_frames_total", "counter", "Frames published to the hub.", double(hub.published));
  metric(out, "vergence_jpeg_encodes_total", "counter", "JPEG encodings (one per frame and option set asked for).", double(hub.encodes));
  metric(out, "vergence_http_handler_failures_total", "counter",
         "HTTP handlers, streams or workers that threw (answered 500, logged; the server went on).",
         double(services.requests.handlerFailures()));
  metric(out, "vergence_http_refused_busy_total", "counter",
         "Connections answered 503 because every worker was busy and the queue was full.",
         double(services.requests.refusedBusyCount()));
  metric(out, "vergence_http_rate_limited_total", "counter", "Changes refused with 429 (rate limit).",
         double(services.requests.rateLimitedCount()));
  metric(out, "vergence_http_access_refused_total", "counter",
         "Requests refused by the access rules (Host, Origin, token, content type).",
         double(services.requests.accessRefusedCount()));
  metric(out, "vergence_http_workers_busy", "gauge", "HTTP workers serving a connection now.",
         double(services.requests.poolBusy()));
  metric(out, "vergence_http_queued_connections", "gauge", "Connections waiting for an HTTP worker.",
         double(services.requests.poolQueued()));
  out << "# HELP vergence_http_requests_total HTTP requests answered, by status code.\n"
      << "# TYPE vergence_http_requests_total counter\n";
  for (const auto& [code, count] : services.requests.snapshot()) {
    out << "vergence_http_requests_total{code=\"" << code << "\"} " << count << '\n';
  }
  return out.str();
}

}  // namespace

void registerHealthRoutes(Router& router, Services& services) {
  json health_op = doc::operation("Camera, servo and loop state: ok, degraded or down, with reasons", "health");
  health_op["responses"]["503"] = {{"description", "down"}, {"content", {{"application/json", json::object()}}}};
  // Open even with http.protect_viewing: health checks carry no token.
  router.add(Method::Get, "/api/health", health_op, [&](const httplib::Request&, httplib::Response& res) {
    Level overall = Level::Ok;
    const json body = healthJson(services, overall);
    sendJson(res, body, overall == Level::Down ? 503 : 200);
  }, RouteOptions().open());
  router.add(Method::Get, "/metrics", doc::operation("Prometheus metrics", "health", "text/plain"),
             [&](const httplib::Request&, httplib::Response& res) {
               res.set_content(metricsText(services), "text/plain; version=0.0.4");
             });
}

}  // namespace vergence::api
