// /api/health (ok / degraded / down, with the reasons) and /metrics (Prometheus text format).
#include <sstream>

#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/status_documents.hpp"
#include "vergence/app/process_memory.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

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
  // Prometheus names carry base units (seconds, metres): promtool refuses "_ms".
  metric(out, "vergence_detect_seconds", "gauge", "Face detection time of the last cycle, both eyes.", s.detect_ms / 1000.0);
  metric(out, "vergence_latency_seconds", "gauge", "Capture to servo command, last cycle.", s.latency_ms / 1000.0);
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
  if (s.depth_mm) metric(out, "vergence_depth_meters", "gauge", "Measured depth of the fixation point.", *s.depth_mm / 1000.0);
  const app::ProcessMemory memory = app::readProcessMemory();
  metric(out, "process_resident_memory_bytes", "gauge", "Resident memory size in bytes.", double(memory.resident_bytes));
  metric(out, "vergence_heap_in_use_bytes", "gauge", "Bytes malloc has handed out and not had back (mmapped chunks included).",
         double(memory.heap_in_use_bytes));
  metric(out, "vergence_heap_free_bytes", "gauge", "Free bytes malloc keeps in its arenas for later.", double(memory.heap_free_bytes));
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
    const HealthReport health = healthReport(services);
    sendJson(res, health.body, health.down ? 503 : 200);
  }, RouteOptions().open());
  router.add(Method::Get, "/metrics", doc::operation("Prometheus metrics", "health", "text/plain"),
             [&](const httplib::Request&, httplib::Response& res) {
               res.set_content(metricsText(services), "text/plain; version=0.0.4");
             });
}

}  // namespace vergence::api
