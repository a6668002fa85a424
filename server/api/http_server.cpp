// cpp-httplib set-up: routes, pool, limits, JSON errors, request counting, exception barriers.
#include "vergence/api/http_server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <stdexcept>

#include <httplib.h>

#include "vergence/api/handler_guard.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/api/socket_stream.hpp"

namespace vergence::api {
namespace {

std::string errorName(int status) {
  switch (status) {
    case 400: return "bad request";
    case 404: return "not found";
    case 405: return "method not allowed";
    case 413: return "body too large";
    case 414: return "uri too long";
    case 507: return "insufficient storage";
    default: return "error " + std::to_string(status);
  }
}

// httplib's server with the connection loop run here rather than in the library: a connection
// the pool refused is answered 503 at once, whatever escapes the request processing (hooks and
// content providers run outside httplib's guard) is caught before it can end the worker, and an
// idle keep-alive connection notices a stopping server within a poll slice.
class GuardedServer final : public httplib::Server {
 public:
  GuardedServer(RequestCounters& counters, std::size_t max_queued) : counters_(counters), max_queued_(max_queued) {}

  // One request of a connection, without the connection's barrier: what escapes reaches the
  // caller (the route fuzz target, which counts that as a broken contract).
  void serveOne(httplib::Stream& stream) {
    bool connection_closed = false;
    takeCloseAfterAnswer();
    process_request(stream, true, connection_closed, nullptr);
    takeCloseAfterAnswer();
  }

 private:
  static constexpr int kPollSliceMs = 50;

  // True when a request starts within the keep-alive timeout (and the server still runs).
  bool waitForRequest(int fd, const SocketStream& stream) const {
    if (stream.hasBuffered()) return true;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(keep_alive_timeout_sec_);
    while (svr_sock_ != INVALID_SOCKET) {
      pollfd p{fd, POLLIN, 0};
      const int n = ::poll(&p, 1, kPollSliceMs);
      if (n > 0) return true;
      if (n < 0 && errno != EINTR) return false;
      if (std::chrono::steady_clock::now() >= deadline) return false;
    }
    return false;
  }

  bool process_and_close_socket(socket_t sock) override {
    if (HttpThreadPool::refusing()) {
      answerBusyAndClose(sock, max_queued_);
      return true;
    }
    bool ok = false;
    try {
      SocketStream stream(sock, static_cast<int>(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000),
                          static_cast<int>(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000));
      for (std::size_t left = keep_alive_max_count_; left > 0 && waitForRequest(sock, stream); --left) {
        bool connection_closed = false;
        takeCloseAfterAnswer();  // nothing left over from an earlier connection on this thread
        ok = process_request(stream, left == 1, connection_closed, nullptr);
        if (takeCloseAfterAnswer() || !ok || connection_closed) break;
      }
    } catch (...) {
      reportFailure(&counters_, "http connection", currentExceptionText());
      ok = false;
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ok;
  }

  RequestCounters& counters_;
  std::size_t max_queued_;
};

}  // namespace

HttpServer::HttpServer(Services& services, const HttpConfig& http)
    : http_(http),
      server_(std::make_unique<GuardedServer>(services.requests, static_cast<std::size_t>(http.max_queued_connections))),
      router_(*server_, &services.requests),
      access_(std::make_unique<AccessGuard>(http, router_, services.requests, AccessGuard::machineName(),
                                            services.web_root)) {
  configure(services);
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::serveOne(httplib::Stream& stream) { static_cast<GuardedServer&>(*server_).serveOne(stream); }

int HttpServer::threadCount() const { return http_.max_stream_clients + kMaxEventClients + kRequestWorkers; }

HttpPoolStats HttpServer::poolStats() const {
  std::lock_guard lock(pool_mutex_);
  return pool_ != nullptr ? pool_->stats() : HttpPoolStats{};
}

void HttpServer::configure(Services& services) {
  const auto threads = static_cast<std::size_t>(threadCount());
  const auto max_queued = static_cast<std::size_t>(http_.max_queued_connections);
  RequestCounters* counters = &services.requests;
  server_->new_task_queue = [this, threads, max_queued, counters] {
    // httplib owns the pool and deletes it when its listen loop ends; the server only looks.
    auto* pool = new HttpThreadPool(threads, max_queued, counters, [this] {
      std::lock_guard lock(pool_mutex_);
      pool_ = nullptr;
    });
    std::lock_guard lock(pool_mutex_);
    pool_ = pool;
    return pool;
  };
  server_->set_payload_max_length(kMaxBodyBytes);
  server_->set_read_timeout(http_.idle_timeout_s, 0);
  server_->set_write_timeout(http_.idle_timeout_s, 0);
  server_->set_keep_alive_timeout(http_.idle_timeout_s);
  server_->set_keep_alive_max_count(100);  // requests per connection before it is closed
  server_->set_tcp_nodelay(true);
  // Counted just before the answer is written (the logger would count after it was sent, so a
  // client could see its answer before /metrics does). httplib calls this outside its guard.
  server_->set_post_routing_handler([counters](const httplib::Request&, httplib::Response& res) {
    counters->count(res.status);
  });
  // Answers httplib makes itself (no route, body too large, ...) get the JSON error shape;
  // a handler's own error body is left alone.
  server_->set_error_handler(
      httplib::Server::HandlerWithResponse([counters](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty() || res.content_length_ > 0) return httplib::Server::HandlerResponse::Unhandled;
        // httplib calls this outside its own exception guard: nothing may escape from here.
        try {
          if (res.status == 413) closeConnectionAfterAnswer();  // the rest of the body is unread
          const std::string detail = res.status == 404   ? "no route for " + req.method + " " + req.path
                                     : res.status == 413 ? "the body is over " + std::to_string(kMaxBodyBytes) + " bytes"
                                                         : errorName(res.status);
          sendError(res, res.status, errorName(res.status), detail);
        } catch (...) {
          reportFailure(counters, "http error answer", currentExceptionText());
          res.set_content(R"({"error": "internal error", "detail": "the error answer could not be made"})",
                          "application/json");
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
  // What throws inside httplib's guard but outside a route handler (reading the body, ...).
  server_->set_exception_handler(
      [counters](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown exception";
        try {
          std::rethrow_exception(ep);
        } catch (...) {
          what = currentExceptionText();
        }
        reportFailure(counters, req.method + " " + req.path, what);
        try {
          sendError(res, 500, "internal error", what);
        } catch (...) {
          res.status = 500;
        }
      });
  // The access rules run before routing (and before the body is read), inside httplib's guard.
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    // A request without Content-Length or Transfer-Encoding has no body (RFC 9112 6.3), as
    // `curl -X POST` sends it; httplib would instead read a POST's body to the end of the
    // connection and answer 400. It reads the length from the headers after this hook, and the
    // request is its own, not const (the hook only sees it so).
    if (!req.has_header("Content-Length") && !req.has_header("Transfer-Encoding")) {
      const_cast<httplib::Request&>(req).set_header("Content-Length", "0");
    }
    return access_->check(req, res);
  });
  registerControlRoutes(router_, services);
  registerCalibrationRoutes(router_, services);
  registerConfigRoutes(router_, services);
  registerHealthRoutes(router_, services);
  registerSimRoutes(router_, services);
  registerEventRoutes(router_, services);
  registerExperimentRoutes(router_, services);
  registerRecordingRoutes(router_, services);
  registerStreamRoutes(router_, services);
  registerStaticRoutes(router_, services);
  registerOpenApiRoutes(router_);
  router_.finish();
}

int HttpServer::start() {
  port_ = http_.port == 0 ? server_->bind_to_any_port(http_.bind)
                          : (server_->bind_to_port(http_.bind, http_.port) ? http_.port : -1);
  if (port_ < 0) {
    throw std::runtime_error("http: cannot listen on " + http_.bind + ":" + std::to_string(http_.port));
  }
  thread_ = std::jthread([this] {
    server_->listen_after_bind();
    listen_returned_ = true;
  });
  return port_;
}

void HttpServer::stop() {
  if (!thread_.joinable()) return;
  // cpp-httplib's stop() acts only once its listen loop runs; a stop that comes sooner (a
  // SIGTERM during start-up) would be lost and the join would wait for ever, so repeat it
  // until the listen thread has returned.
  while (!listen_returned_) {
    server_->stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  thread_.join();
}

}  // namespace vergence::api
