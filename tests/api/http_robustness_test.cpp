// Nothing thrown on an HTTP thread ends the server, and the job queue is bounded: a failing
// handler answers 500 JSON (logged with its route, counted in /metrics and /api/health), a failing
// stream ends only itself, and a connection that finds every worker busy and the queue full is
// answered 503 JSON at once.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "api/api_fixture.hpp"
#include "api/test_rigs.hpp"
#include "vergence/api/handler_guard.hpp"
#include "vergence/api/http_thread_pool.hpp"
#include "vergence/api/router.hpp"
#include "vergence/log/log.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

// Collects the log lines while it lives.
class LogCapture {
 public:
  LogCapture() {
    log::setSink([this](std::string_view line) {
      std::lock_guard lock(mutex_);
      lines_.emplace_back(line);
    });
  }
  ~LogCapture() { log::setSink({}); }
  std::string all() const {
    std::lock_guard lock(mutex_);
    std::string text;
    for (const auto& line : lines_) text += line + "\n";
    return text;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

// A plain httplib server with routes registered through the Router, on a free loopback port.
class RouterServer {
 public:
  explicit RouterServer(const std::function<void(api::Router&, api::RequestCounters&)>& add)
      : router_(server_, &counters_) {
    add(router_, counters_);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::jthread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ~RouterServer() {
    server_.stop();
    thread_.join();
  }
  int port() const { return port_; }
  api::RequestCounters& counters() { return counters_; }

 private:
  httplib::Server server_;
  api::RequestCounters counters_;
  api::Router router_;
  int port_ = 0;
  std::jthread thread_;
};

TEST(HandlerGuard, AThrowingHandlerAnswers500JsonNamingTheRouteAndIsLoggedAndCounted) {
  LogCapture log;
  RouterServer server([](api::Router& router, api::RequestCounters&) {
    router.add(api::Method::Post, "/boom/{what}", json::object(), [](const httplib::Request&, httplib::Response& res) {
      res.set_header("X-Half-Done", "1");
      throw std::runtime_error("the widget broke");
    });
    router.add(api::Method::Get, "/fine", json::object(),
               [](const httplib::Request&, httplib::Response& res) { res.set_content("ok", "text/plain"); });
  });
  const JsonReply reply = request(server.port(), "POST", "/boom/now", json::object());
  EXPECT_EQ(reply.status, 500);
  ASSERT_TRUE(reply.body.is_object()) << reply.raw;
  EXPECT_EQ(reply.body["error"], "internal error");
  EXPECT_NE(reply.body["detail"].get<std::string>().find("the widget broke"), std::string::npos) << reply.raw;
  EXPECT_EQ(reply.headers.count("X-Half-Done"), 0u) << "a half-made answer is not sent";
  EXPECT_EQ(server.counters().handlerFailures(), 1u);
  EXPECT_NE(server.counters().lastFailure().find("POST /boom/{what} (/boom/now)"), std::string::npos)
      << server.counters().lastFailure();
  EXPECT_NE(log.all().find("http: POST /boom/{what} (/boom/now): the widget broke"), std::string::npos) << log.all();
  EXPECT_EQ(request(server.port(), "GET", "/fine").raw, "ok");
}

TEST(HandlerGuard, AThrowingStreamEndsThatStreamOnlyAndIsCounted) {
  LogCapture log;
  RouterServer server([](api::Router& router, api::RequestCounters& counters) {
    router.add(api::Method::Get, "/stream", json::object(), [&counters](const httplib::Request&, httplib::Response& res) {
      auto parts = std::make_shared<int>(0);
      res.set_content_provider("text/plain", api::guardProvider("test stream", [parts](std::size_t, httplib::DataSink& sink) {
        if (++*parts == 3) throw std::logic_error("part three is cursed");
        return sink.write("part\n", 5);
      }, counters));
    });
    router.add(api::Method::Get, "/fine", json::object(),
               [](const httplib::Request&, httplib::Response& res) { res.set_content("ok", "text/plain"); });
  });
  httplib::Client client("127.0.0.1", server.port());
  const auto result = client.Get("/stream");
  // httplib's provider would have reached std::terminate; guarded, the answer just ends.
  ASSERT_TRUE(result);
  EXPECT_EQ(result->body, "part\npart\n");
  EXPECT_EQ(server.counters().handlerFailures(), 1u);
  EXPECT_NE(log.all().find("test stream: part three is cursed"), std::string::npos) << log.all();
  EXPECT_EQ(request(server.port(), "GET", "/fine").raw, "ok");
}

// The simulated rig with a simulation that fails when asked for its state.
class BrokenSimulation : public rig::SimulationControl {
 public:
  rig::SimulationState simulationState() const override { throw std::runtime_error("ground truth unavailable"); }
  void placeTarget(const cv::Vec3d&) override {}
  void setTargetMotion(const SimTargetConfig&) override {}
};

class BrokenSimulationRig : public rig::Rig {
 public:
  explicit BrokenSimulationRig(const Config& config) : inner_(app::makeRig(config)) {}
  rig::Clock& clock() override { return inner_->clock(); }
  rig::StereoCamera& cameras() override { return inner_->cameras(); }
  rig::ServoController& servos() override { return inner_->servos(); }
  rig::SimulationControl* simulation() override { return &broken_; }

 private:
  std::unique_ptr<rig::Rig> inner_;
  BrokenSimulation broken_;
};

double metricValue(const std::string& text, const std::string& name) {
  const auto at = text.find("\n" + name + " ");
  return at == std::string::npos ? -1 : std::stod(text.substr(at + name.size() + 2));
}

TEST(HandlerGuard, AFailingRouteOfTheRealServerIs500AndShowsInMetricsAndHealth) {
  LogCapture log;
  const Config config = apiTestConfig();
  auto app = startApp(config, std::make_unique<BrokenSimulationRig>(config));
  for (int i = 0; i < 3; ++i) {
    const JsonReply reply = request(app->port(), "GET", "/api/sim");
    EXPECT_EQ(reply.status, 500);
    EXPECT_EQ(reply.body["error"], "internal error") << reply.raw;
  }
  EXPECT_EQ(request(app->port(), "GET", "/api/status").status, 200);
  EXPECT_EQ(metricValue(request(app->port(), "GET", "/metrics").raw, "vergence_http_handler_failures_total"), 3);
  const JsonReply health = request(app->port(), "GET", "/api/health");
  EXPECT_EQ(health.body["checks"]["http"]["handler_failures"], 3) << health.raw;
  EXPECT_NE(health.body["checks"]["http"]["last_failure"].get<std::string>().find("GET /api/sim"), std::string::npos)
      << health.raw;
  EXPECT_NE(log.all().find("ground truth unavailable"), std::string::npos) << log.all();
}

// A job that holds its worker until released.
class Gate {
 public:
  void wait() {
    std::unique_lock lock(mutex_);
    ++waiting_;
    changed_.notify_all();
    changed_.wait(lock, [this] { return open_; });
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }
  bool waitForWaiters(int n) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, std::chrono::seconds(30), [&] { return waiting_ >= n; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int waiting_ = 0;
  bool open_ = false;
};

TEST(HttpThreadPool, BeyondTheQueueBoundAJobRunsAsARefusal) {
  api::RequestCounters counters;
  api::HttpThreadPool pool(2, 3, &counters);
  Gate gate;
  std::atomic<int> ran{0}, refused{0};
  auto job = [&] {
    if (api::HttpThreadPool::refusing()) {
      ++refused;
      return;
    }
    gate.wait();
    ++ran;
  };
  pool.enqueue(job);
  pool.enqueue(job);
  ASSERT_TRUE(gate.waitForWaiters(2));  // both workers busy
  EXPECT_EQ(pool.stats().busy, 2u);
  for (int i = 0; i < 3; ++i) pool.enqueue(job);  // the queue takes three
  EXPECT_EQ(pool.stats().queued, 3u);
  EXPECT_EQ(counters.poolQueued(), 3u);
  pool.enqueue(job);  // the fourth finds it full
  pool.enqueue(job);
  EXPECT_EQ(pool.stats().refused, 2u);
  gate.open();
  pool.shutdown();
  EXPECT_EQ(ran.load(), 5);
  EXPECT_EQ(refused.load(), 2);
  EXPECT_EQ(counters.refusedBusyCount(), 2u);
  EXPECT_EQ(counters.snapshot()[503], 2u);
}

TEST(HttpThreadPool, AThrowingJobIsCountedAndTheWorkerGoesOn) {
  api::RequestCounters counters;
  LogCapture log;
  std::atomic<int> ran{0};
  {
    api::HttpThreadPool pool(1, 4, &counters);
    pool.enqueue([] { throw std::runtime_error("connection exploded"); });
    pool.enqueue([&] { ++ran; });
  }
  EXPECT_EQ(ran.load(), 1);
  EXPECT_EQ(counters.handlerFailures(), 1u);
  EXPECT_NE(log.all().find("http worker: connection exploded"), std::string::npos) << log.all();
}

TEST(HttpThreadPool, TheBusyAnswerIs503JsonWithRetryAfter) {
  int pair[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, pair), 0);
  const std::string get = "GET /api/status HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  ASSERT_EQ(::send(pair[0], get.data(), get.size(), 0), static_cast<ssize_t>(get.size()));
  api::answerBusyAndClose(pair[1], 7);
  std::string answer;
  char buffer[1024];
  for (ssize_t n; (n = ::recv(pair[0], buffer, sizeof buffer, 0)) > 0;) answer.append(buffer, static_cast<std::size_t>(n));
  ::close(pair[0]);
  ASSERT_EQ(answer.rfind("HTTP/1.1 503 ", 0), 0u) << answer;
  EXPECT_NE(answer.find("\r\nRetry-After: 1\r\n"), std::string::npos) << answer;
  EXPECT_NE(answer.find("\r\nContent-Type: application/json\r\n"), std::string::npos) << answer;
  const json body = json::parse(answer.substr(answer.find("\r\n\r\n") + 4));
  EXPECT_EQ(body["error"], "server busy");
  EXPECT_NE(body["detail"].get<std::string>().find("7 connections"), std::string::npos) << body;
}

// A connection that sends nothing holds a worker until the idle timeout (long here).
int idleConnection(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool eventually(const std::function<bool()>& condition) {
  for (int i = 0; i < 600; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(HttpQueue, WithEveryWorkerBusyAndTheQueueFullARequestGets503AndTheServerRecovers) {
  Config config = apiTestConfig();
  config.http.max_stream_clients = 1;
  config.http.max_queued_connections = 2;
  config.http.idle_timeout_s = 600;  // the idle connections hold their workers for the whole test
  auto app = startApp(config);
  const int threads = app->http().threadCount();
  std::vector<int> idle;
  for (int i = 0; i < threads; ++i) idle.push_back(idleConnection(app->port()));
  ASSERT_TRUE(eventually([&] { return app->http().poolStats().busy == static_cast<std::size_t>(threads); }));
  for (int i = 0; i < 2; ++i) idle.push_back(idleConnection(app->port()));
  ASSERT_TRUE(eventually([&] { return app->http().poolStats().queued == 2u; }));
  const JsonReply busy = request(app->port(), "GET", "/api/status");
  EXPECT_EQ(busy.status, 503);
  EXPECT_EQ(busy.body["error"], "server busy") << busy.raw;
  EXPECT_EQ(busy.headers.find("Retry-After")->second, "1");
  for (const int fd : idle) ::close(fd);
  ASSERT_TRUE(eventually([&] { return app->http().poolStats().busy == 0u; }));
  EXPECT_EQ(request(app->port(), "GET", "/api/status").status, 200);
  const std::string metrics = request(app->port(), "GET", "/metrics").raw;
  EXPECT_EQ(metricValue(metrics, "vergence_http_refused_busy_total"), 1) << metrics;
}

}  // namespace
}  // namespace vergence::testing
