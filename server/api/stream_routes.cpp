// MJPEG streams and snapshots of the newest frame, with mjpg-streamer's URLs on / beside ours.
// A stream client holds one pool thread; it waits on the hub and skips to the newest frame,
// so a slow client only loses frames itself and never holds up the loop or the others.
#include <chrono>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "vergence/api/handler_guard.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/mjpeg.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/static_files.hpp"
#include "vergence/api/stream_request.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kFirstFrameWaitS = 2.0;  // a source that gives nothing this long is down
constexpr double kPollS = 0.5;            // how often a waiting stream notices shutdown

struct StreamSession {
  ClientLimiter::Lease lease;
  const rig::Clock* clock = nullptr;
  StreamRequest request;
  std::uint64_t last_sequence = 0;
  Clock::time_point next_due{};
  std::string buffer;
};

// Sleeps until `due` in short slices, so a stopping server is never kept waiting.
void waitUntil(Clock::time_point due, const hub::FrameHub& hub) {
  while (!hub.closed() && Clock::now() < due) {
    std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(100)));
  }
}

// mjpg-streamer's X-Timestamp: wall-clock seconds of the view's own exposure (a stereo view:
// the left eye's), so a reader on this machine or an NTP-synchronised one can use it as is.
double wallTimestamp(const hub::HubFrame& frame, hub::View view, const rig::Clock& clock) {
  return frame.timestampS(view) + rig::wallClockOffsetS(clock);
}

// One part per call; false ends the stream (shutdown or the client went away).
bool writeNextPart(StreamSession& session, const hub::FrameHub& hub, httplib::DataSink& sink) {
  auto frame = hub.waitNewer(session.last_sequence, kPollS);
  if (hub.closed()) return false;
  if (!frame) return sink.is_writable();
  if (session.request.max_fps > 0 && Clock::now() < session.next_due) {
    waitUntil(session.next_due, hub);
    if (hub.closed()) return false;
    frame = hub.latest();
  }
  session.last_sequence = frame->sequence();
  const hub::SharedJpeg jpeg = frame->jpeg(session.request.options);
  if (!jpeg) return true;
  session.buffer.clear();
  mjpeg::appendPart(session.buffer, *jpeg, wallTimestamp(*frame, session.request.options.view, *session.clock));
  if (!sink.write(session.buffer.data(), session.buffer.size())) return false;
  if (session.request.max_fps > 0) {
    const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / session.request.max_fps));
    session.next_due = std::max(session.next_due + interval, Clock::now() - interval);
  }
  return true;
}

bool cameraUp(const Services& services, hub::View view) {
  const rig::StereoCameraStatus cameras = services.loop.status().cameras;
  if (view == hub::View::Left) return cameras.left.ok;
  if (view == hub::View::Right) return cameras.right.ok;
  return cameras.left.ok && cameras.right.ok;
}

// The newest frame, or null after answering 503 when the source gives none.
std::shared_ptr<const hub::HubFrame> frameOr503(Services& services, hub::View view, httplib::Response& res) {
  auto frame = services.hub.latest();
  if (!frame) frame = services.hub.waitNewer(0, kFirstFrameWaitS);
  if (!frame || !cameraUp(services, view)) {
    sendError(res, 503, "source down", std::string("no frames from the ") + hub::viewName(view) + " camera");
    return nullptr;
  }
  return frame;
}

void serveStream(const httplib::Request& req, httplib::Response& res, Services& services, hub::View view) {
  auto request = parseStreamRequest(req, view, res);
  if (!request) return;
  auto session = std::make_shared<StreamSession>();
  session->lease = services.streams.tryAcquire();
  if (!session->lease) {
    sendError(res, 503, "too many stream clients",
              "the cap is " + std::to_string(services.streams.limit()) + " (http.max_stream_clients)");
    return;
  }
  if (!frameOr503(services, view, res)) return;
  session->request = *request;
  session->clock = &services.rig.clock();
  res.set_header("Cache-Control", "no-cache, no-store, must-revalidate");
  res.set_header("Pragma", "no-cache");
  const hub::FrameHub& hub = services.hub;
  res.set_content_provider(
      mjpeg::contentType(),
      guardProvider(std::string("MJPEG stream ") + hub::viewName(view),
                    [session, &hub](std::size_t, httplib::DataSink& sink) { return writeNextPart(*session, hub, sink); },
                    services.requests));
}

void serveSnapshot(const httplib::Request& req, httplib::Response& res, Services& services, hub::View view) {
  const auto request = parseStreamRequest(req, view, res);
  if (!request) return;
  const auto frame = frameOr503(services, view, res);
  if (!frame) return;
  const hub::SharedJpeg jpeg = frame->jpeg(request->options);
  if (!jpeg) {
    sendError(res, 503, "source down", std::string("the newest frame has no ") + hub::viewName(view) + " image");
    return;
  }
  res.set_header("Cache-Control", "no-cache, no-store, must-revalidate");
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%.6f", wallTimestamp(*frame, request->options.view, services.rig.clock()));
  res.set_header("X-Timestamp", stamp);
  res.set_content(reinterpret_cast<const char*>(jpeg->data()), jpeg->size(), "image/jpeg");
}

// The {view} path part, or nullopt after a 404.
std::optional<hub::View> viewOr404(const std::string& name, httplib::Response& res) {
  const auto view = hub::viewFromName(name);
  if (!view) sendError(res, 404, "not found", "no view \"" + name + "\"; use left, right or stereo");
  return view;
}

// mjpg-streamer: /?action=stream|snapshot[&eye=left|right|stereo]; / alone is the dashboard.
void serveRoot(const httplib::Request& req, httplib::Response& res, Services& services) {
  if (!req.has_param("action")) {
    serveWebFile(res, services.web_root, "index.html");
    return;
  }
  const std::string action = req.get_param_value("action");
  const std::string eye = req.has_param("eye") ? req.get_param_value("eye") : "left";
  const auto view = hub::viewFromName(eye);
  if (!view) {
    sendError(res, 400, "bad value", "eye=" + eye + " is not one of left, right, stereo");
  } else if (action == "stream") {
    serveStream(req, res, services, *view);
  } else if (action == "snapshot") {
    serveSnapshot(req, res, services, *view);
  } else {
    sendError(res, 400, "bad value", "action=" + action + " is not one of stream, snapshot");
  }
}

json& withStreamParameters(json& op) {
  doc::withParameter(op, "quality", "query", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100}}, "JPEG quality (default 80)");
  doc::withParameter(op, "width", "query", {{"type", "integer"}, {"minimum", 16}}, "scale to this width, aspect kept");
  doc::withParameter(op, "overlay", "query", {{"type", "string"}, {"enum", {"0", "1", "true", "false"}}},
                     "face boxes, image centre cross and depth");
  doc::withError(op, 400, "bad option (named)");
  doc::withError(op, 503, "source down");
  return op;
}

json viewSchema() { return {{"type", "string"}, {"enum", {"left", "right", "stereo"}}}; }

}  // namespace

void registerStreamRoutes(Router& router, Services& services) {
  json stream_op = doc::operation("MJPEG stream of one eye or both side by side", "streams", "multipart/x-mixed-replace");
  doc::withParameter(stream_op, "view", "path", viewSchema(), "left, right or stereo");
  withStreamParameters(stream_op);
  doc::withParameter(stream_op, "fps", "query", {{"type", "number"}, {"exclusiveMinimum", 0}}, "frame rate cap");
  doc::withError(stream_op, 404, "no such view");
  stream_op["responses"]["503"]["description"] = "source down, or too many stream clients";
  const RouteOptions with_query_token = RouteOptions().tokenInQuery();
  router.add(Method::Get, "/stream/{view}.mjpg", stream_op, [&](const httplib::Request& req, httplib::Response& res) {
    if (const auto view = viewOr404(req.matches[1], res)) serveStream(req, res, services, *view);
  }, with_query_token);

  json snap_op = doc::operation("The newest frame as one JPEG", "streams", "image/jpeg");
  doc::withParameter(snap_op, "view", "path", viewSchema(), "left, right or stereo");
  withStreamParameters(snap_op);
  doc::withError(snap_op, 404, "no such view");
  router.add(Method::Get, "/snapshot/{view}.jpg", snap_op, [&](const httplib::Request& req, httplib::Response& res) {
    if (const auto view = viewOr404(req.matches[1], res)) serveSnapshot(req, res, services, *view);
  }, with_query_token);

  json root_op = doc::operation("The dashboard; with action=stream|snapshot, mjpg-streamer's URLs", "dashboard", "text/html");
  doc::withParameter(root_op, "action", "query", {{"type", "string"}, {"enum", {"stream", "snapshot"}}}, "mjpg-streamer action");
  doc::withParameter(root_op, "eye", "query", viewSchema(), "view for the action (default left)");
  withStreamParameters(root_op);
  router.add(Method::Get, "/", root_op,
             [&](const httplib::Request& req, httplib::Response& res) { serveRoot(req, res, services); },
             RouteOptions().tokenInQuery().loginPage());
}

}  // namespace vergence::api
