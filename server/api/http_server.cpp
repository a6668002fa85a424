// cpp-httplib set-up: routes, pool, limits, JSON errors, request counting.
#include "vergence/api/http_server.hpp"

#include <chrono>
#include <stdexcept>

#include <httplib.h>

#include "vergence/api/http_json.hpp"
#include "vergence/api/http_thread_pool.hpp"
#include "vergence/api/routes.hpp"

namespace vergence::api {
namespace {

std::string errorName(int status) {
  switch (status) {
    case 400: return "bad request";
    case 404: return "not found";
    case 405: return "method not allowed";
    case 413: return "body too large";
    case 414: return "uri too long";
    default: return "error " + std::to_string(status);
  }
}

}  // namespace

HttpServer::HttpServer(Services& services, const HttpConfig& http)
    : http_(http), server_(std::make_unique<httplib::Server>()), router_(*server_) {
  configure(services);
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::configure(Services& services) {
  const int threads = http_.max_stream_clients + kMaxEventClients + kRequestWorkers;
  server_->new_task_queue = [threads] { return new HttpThreadPool(static_cast<std::size_t>(threads)); };
  server_->set_payload_max_length(kMaxBodyBytes);
  server_->set_read_timeout(5, 0);
  server_->set_write_timeout(5, 0);
  server_->set_keep_alive_timeout(5);
  server_->set_tcp_nodelay(true);
  server_->set_logger([&services](const httplib::Request&, const httplib::Response& res) {
    services.requests.count(res.status);
  });
  // Answers httplib makes itself (no route, body too large, ...) get the JSON error shape;
  // a handler's own error body is left alone.
  server_->set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty() || res.content_length_ > 0) return httplib::Server::HandlerResponse::Unhandled;
    // httplib calls this outside its own exception guard: nothing may escape from here.
    try {
      const std::string detail = res.status == 404   ? "no route for " + req.method + " " + req.path
                                 : res.status == 413 ? "the body is over " + std::to_string(kMaxBodyBytes) + " bytes"
                                                     : errorName(res.status);
      sendError(res, res.status, errorName(res.status), detail);
    } catch (...) {
      res.set_content(R"({"error": "internal error", "detail": "the error answer could not be made"})",
                      "application/json");
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  server_->set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string detail = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      detail = e.what();
    } catch (...) {
    }
    sendError(res, 500, "internal error", detail);
  });
  registerControlRoutes(router_, services);
  registerConfigRoutes(router_, services);
  registerHealthRoutes(router_, services);
  registerSimRoutes(router_, services);
  registerEventRoutes(router_, services);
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
