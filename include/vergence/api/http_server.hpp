// The HTTP server: cpp-httplib with every route area registered, a pool sized for the capped
// stream clients with a bounded queue, JSON errors for everything httplib answers itself (404,
// 413, ...), and no exception left to reach std::terminate on any of its threads.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "vergence/api/access_guard.hpp"
#include "vergence/api/http_thread_pool.hpp"
#include "vergence/api/router.hpp"
#include "vergence/api/services.hpp"
#include "vergence/config/config.hpp"

namespace httplib {
class Server;
class Stream;
}  // namespace httplib

namespace vergence::api {

inline constexpr int kMaxEventClients = 16;
inline constexpr int kRequestWorkers = 16;  // short requests, beside the long-lived streams

class HttpServer {
 public:
  HttpServer(Services& services, const HttpConfig& http);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds http.bind:http.port (0: a free port) and serves on its own thread. Returns the port;
  // throws std::runtime_error when the address cannot be bound.
  int start();
  // Stops accepting, ends every connection and joins. Long-lived streams end when the hub closes.
  void stop();
  int port() const { return port_; }
  const Router& router() const { return router_; }
  // Reads one request from `stream` and writes its answer there, through everything a
  // connection's request meets (access rules, routing, the handlers, httplib's own error
  // answers, the counters) but without a socket, the pool or the listen thread: how the route
  // fuzz target drives the real server in-process. Needs no start(); an exception that escapes
  // the handlers' guards reaches the caller.
  void serveOne(httplib::Stream& stream);
  // The worker pool's state (all zero before start).
  HttpPoolStats poolStats() const;
  // Workers in the pool: the stream cap, the event cap and the short-request workers.
  int threadCount() const;

 private:
  void configure(Services& services);

  HttpConfig http_;
  std::unique_ptr<httplib::Server> server_;
  Router router_;
  std::unique_ptr<AccessGuard> access_;  // reads router_'s routes as each request comes
  mutable std::mutex pool_mutex_;
  HttpThreadPool* pool_ = nullptr;  // made and deleted by httplib's listen loop
  std::atomic<bool> listen_returned_{false};
  std::jthread thread_;
  int port_ = -1;
};

}  // namespace vergence::api
