// /api/events: Server-Sent Events, one `status` event per control cycle, at most 30 a second,
// and one a second while no frames come, so a client always sees the loop's state.
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "vergence/api/handler_guard.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/status_documents.hpp"

namespace vergence::api {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kMinInterval = std::chrono::microseconds(1'000'000 / 30);
constexpr double kHeartbeatS = 1.0;

struct EventSession {
  ClientLimiter::Lease lease;
  std::uint64_t last_sequence = 0;
  Clock::time_point last_sent{};
  bool greeted = false;
};

std::string statusEvent(const Services& services) {
  return "event: status\ndata: " + jsonText(statusJson(services)) + "\n\n";
}

bool writeNextEvent(EventSession& session, const Services& services, httplib::DataSink& sink) {
  std::string text;
  if (!session.greeted) {
    // The browser's EventSource reconnects after this long when the server restarts.
    text = "retry: 1000\n\n";
    session.greeted = true;
  } else {
    const auto frame = services.hub.waitNewer(session.last_sequence, kHeartbeatS);
    if (services.hub.closed()) return false;
    if (frame) session.last_sequence = frame->sequence();
    const auto due = session.last_sent + kMinInterval;
    if (Clock::now() < due) std::this_thread::sleep_until(due);
  }
  text += statusEvent(services);
  session.last_sent = Clock::now();
  return sink.write(text.data(), text.size());
}

}  // namespace

void registerEventRoutes(Router& router, Services& services) {
  nlohmann::json op = doc::operation("Server-Sent Events: one `status` event per cycle, at most 30/s", "control",
                                     "text/event-stream");
  doc::withError(op, 503, "too many event clients");
  router.add(Method::Get, "/api/events", op, [&](const httplib::Request&, httplib::Response& res) {
    auto session = std::make_shared<EventSession>();
    session->lease = services.events.tryAcquire();
    if (!session->lease) {
      sendError(res, 503, "too many event clients", "the cap is " + std::to_string(services.events.limit()));
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    const Services& shared = services;
    res.set_content_provider(
        "text/event-stream",
        guardProvider("event stream",
                      [session, &shared](std::size_t, httplib::DataSink& sink) {
                        return writeNextEvent(*session, shared, sink);
                      },
                      services.requests));
  }, RouteOptions().tokenInQuery());
}

}  // namespace vergence::api
