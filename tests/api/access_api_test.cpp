// The access rules over loopback (CONTRACT.md "Access"): Host, Origin, token, content type and
// rate limit on a real server, the order in which they are checked, protected viewing with
// ?token= on streams, and the token kept out of every answer.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "api/api_fixture.hpp"
#include "vergence/api/access_guard.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

constexpr const char* kToken = "t0ken-for-the-access-tests";

struct Sent {
  int status = 0;
  json body;
  std::string raw;
  httplib::Headers headers;
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
};

// One request with exactly these headers (a Host given here replaces the client's own).
Sent send(int port, const std::string& method, const std::string& path, const httplib::Headers& headers = {},
          const std::string& body = "", const std::string& content_type = "") {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  httplib::Request req;
  req.method = method;
  req.path = path;
  req.headers = headers;
  if (!content_type.empty()) req.set_header("Content-Type", content_type);
  req.body = body;
  Sent sent;
  httplib::Result result = client.send(req);
  if (!result) {
    sent.status = -1;
    sent.raw = httplib::to_string(result.error());
    return sent;
  }
  sent.status = result->status;
  sent.raw = result->body;
  sent.headers = result->headers;
  sent.body = json::parse(result->body, nullptr, false);
  return sent;
}

// The status of one request written byte for byte (httplib's client adds a Content-Type of its
// own to a body that has none).
int rawStatus(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string answer;
  char buffer[4096];
  for (ssize_t n; answer.find("\r\n") == std::string::npos && (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) {
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return answer.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(answer.c_str() + 9) : -1;
}

// /api/health, given time: it is 503 until the head has its first frames (on a loaded machine,
// a while after the start), so the access test waits for its 200.
int healthStatus(int port) {
  int status = 0;
  for (int i = 0; i < 400 && (status = send(port, "GET", "/api/health").status) != 200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  return status;
}

httplib::Headers bearer(const std::string& token = kToken) { return {{"Authorization", "Bearer " + token}}; }
httplib::Headers with(httplib::Headers headers, const std::string& name, const std::string& value) {
  headers.emplace(name, value);
  return headers;
}

std::string self(int port) { return "http://127.0.0.1:" + std::to_string(port); }

// A server without a token: the browser-facing rules (Host, Origin, content type) still hold.
class OpenAccess : public SharedServerTest {};

TEST_F(OpenAccess, AForeignOriginMayNotChangeAnythingButMayLook) {
  Sent sent = send(port(), "POST", "/api/recenter", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(sent.status, 403);
  EXPECT_EQ(sent.body["error"], "foreign origin") << sent.raw;
  EXPECT_NE(sent.body["detail"].get<std::string>().find("http.allowed_origins"), std::string::npos);
  // The issue's own case: a "simple" cross-site jog with text/plain that no browser preflights.
  sent = send(port(), "POST", "/api/jog", {{"Origin", "http://evil.example"}}, R"({"joint":"pan","delta_deg":30})",
              "text/plain");
  EXPECT_EQ(sent.status, 403);
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {{"Origin", "null"}}).status, 403);
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {{"Origin", self(port() + 1)}}).status, 403) << "another port";
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {{"Origin", self(port())}}).status, 200);
  EXPECT_EQ(send(port(), "POST", "/api/recenter").status, 200) << "curl, ffmpeg, OpenCV send no Origin";
  EXPECT_EQ(send(port(), "GET", "/api/status", {{"Origin", "http://evil.example"}}).status, 200);
}

TEST_F(OpenAccess, ANonJsonBodyIs415AndNoTypeOrNoBodyIsFine) {
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"}) {
    const Sent sent = send(port(), "PUT", "/api/mode", {}, R"({"mode":"geometric"})", type);
    EXPECT_EQ(sent.status, 415) << type;
    EXPECT_EQ(sent.body["error"], "unsupported media type") << sent.raw;
  }
  EXPECT_EQ(send(port(), "PUT", "/api/mode", {}, R"({"mode":"geometric"})", "application/json; charset=utf-8").status, 200);
  const std::string body = R"({"mode":"geometric"})";
  EXPECT_EQ(rawStatus(port(), "PUT /api/mode HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: " +
                                  std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body),
            200)
      << "no Content-Type";
  EXPECT_EQ(rawStatus(port(), "POST /api/recenter HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"), 200)
      << "no body and no Content-Length, as curl -X POST sends it";
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {}, "", "text/plain").status, 200) << "no body";
  // The connection of a refused body is closed, so the unread body is never taken for a request.
  EXPECT_EQ(send(port(), "PUT", "/api/mode", {}, R"({"mode":"geometric"})", "text/plain").header("Connection"), "close");
}

TEST_F(OpenAccess, AHostThatIsAForeignNameIs403OnEveryRequestAndAddressesPass) {
  for (const char* path : {"/api/status", "/api/health", "/stream/left.mjpg", "/snapshot/left.jpg", "/api/events",
                           "/", "/app.js", "/no-such-thing"}) {
    const Sent sent = send(port(), "GET", path, {{"Host", "evil.example:" + std::to_string(port())}});
    EXPECT_EQ(sent.status, 403) << path;
    EXPECT_EQ(sent.body["error"], "unknown host") << path << ": " << sent.raw;
  }
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {{"Host", "rebound.attacker.example"}}).status, 403);
  const std::string p = ":" + std::to_string(port());
  for (const std::string& host : std::vector<std::string>{"127.0.0.1" + p, "127.0.0.1", "localhost" + p, "localhost", "[::1]" + p, "[::1]",
                                 "192.168.7.7" + p, "10.1.2.3", api::AccessGuard::machineName() + p}) {
    EXPECT_EQ(send(port(), "GET", "/api/status", {{"Host", host}}).status, 200) << host;
  }
  EXPECT_EQ(send(port(), "GET", "/api/status", {{"Host", "a b"}}).status, 400);
}

TEST_F(OpenAccess, CorsIsOffUnlessConfigured) {
  const Sent status = send(port(), "GET", "/api/status", {{"Origin", "http://app.example"}});
  EXPECT_EQ(status.header("Access-Control-Allow-Origin"), "");
  const Sent snapshot = send(port(), "GET", "/snapshot/left.jpg", {{"Origin", "http://app.example"}});
  EXPECT_EQ(snapshot.status, 200);
  EXPECT_EQ(snapshot.header("Access-Control-Allow-Origin"), "");
  EXPECT_NE(send(port(), "OPTIONS", "/api/jog", {{"Origin", "http://app.example"}}).status, 204);
}

TEST(ConfiguredAccess, AllowedHostsOriginsAndCorsOrigins) {
  Config config = apiTestConfig();
  config.http.allowed_hosts = {"head.example.org", "cam.example:8080"};
  config.http.allowed_origins = {"https://proxy.example", "tool.example:9000"};
  config.http.cors_origins = {"http://app.example:3000"};
  auto app = startApp(config);
  const int port = app->port();
  EXPECT_EQ(send(port, "GET", "/api/status", {{"Host", "head.example.org"}}).status, 200);
  EXPECT_EQ(send(port, "GET", "/api/status", {{"Host", "other.example.org"}}).status, 403);
  EXPECT_EQ(send(port, "POST", "/api/recenter", {{"Origin", "https://proxy.example"}}).status, 200);
  EXPECT_EQ(send(port, "POST", "/api/recenter", {{"Origin", "https://proxy.example:8443"}}).status, 403);
  // An entry without a scheme stands for http and https; a host's port is not compared.
  EXPECT_EQ(send(port, "POST", "/api/recenter", {{"Origin", "http://tool.example:9000"}}).status, 200);
  EXPECT_EQ(send(port, "POST", "/api/recenter", {{"Origin", "https://tool.example:9000"}}).status, 200);
  EXPECT_EQ(send(port, "POST", "/api/recenter", {{"Origin", "http://tool.example:9001"}}).status, 403);
  EXPECT_EQ(send(port, "GET", "/api/status", {{"Host", "cam.example:9999"}}).status, 200);
  const Sent cors = send(port, "POST", "/api/recenter", {{"Origin", "http://app.example:3000"}});
  EXPECT_EQ(cors.status, 200);
  EXPECT_EQ(cors.header("Access-Control-Allow-Origin"), "http://app.example:3000");
  const Sent preflight = send(port, "OPTIONS", "/api/jog", {{"Origin", "http://app.example:3000"},
                                                           {"Access-Control-Request-Method", "POST"}});
  EXPECT_EQ(preflight.status, 204);
  EXPECT_NE(preflight.header("Access-Control-Allow-Headers").find("Authorization"), std::string::npos);
  EXPECT_EQ(send(port, "GET", "/api/status", {{"Origin", "http://elsewhere.example"}}).header("Access-Control-Allow-Origin"), "");
  const json echo = send(port, "GET", "/api/config").body["http"];
  EXPECT_EQ(echo["allowed_hosts"], json::array({"head.example.org", "cam.example:8080"}));
  EXPECT_EQ(echo["cors_origins"], json::array({"http://app.example:3000"}));
}

// A server with a token: every change needs it, viewing stays open.
class TokenAccess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Config config = apiTestConfig();
    config.http.token = kToken;
    app_ = startApp(config);
  }
  static void TearDownTestSuite() { app_.reset(); }
  static int port() { return app_->port(); }
  static inline std::unique_ptr<app::Application> app_;
};

// A request to a route's path, its {parameters} filled in.
std::string concretePath(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '{') {
      i = path.find('}', i);
      out += "left";
    } else {
      out += path[i];
    }
  }
  return out;
}

TEST_F(TokenAccess, EveryRouteThatIsNotAGetNeedsTheToken) {
  int changes = 0;
  for (const api::Route& route : app_->http().router().routes()) {
    if (route.method == api::Method::Get) continue;
    ++changes;
    const std::string method = api::methodName(route.method);
    const std::string path = concretePath(route.path);
    Sent sent = send(port(), method, path, {}, "{}", "application/json");
    EXPECT_EQ(sent.status, 401) << method << " " << path;
    EXPECT_EQ(sent.body["error"], "token required") << method << " " << path << ": " << sent.raw;
    EXPECT_EQ(sent.header("WWW-Authenticate"), "Bearer realm=\"vergence\"") << method << " " << path;
    sent = send(port(), method, path, bearer("not-the-token"), "{}", "application/json");
    EXPECT_EQ(sent.status, 403) << method << " " << path;
    EXPECT_EQ(sent.body["error"], "wrong token") << method << " " << path;
    // In a URL the token is never taken for a change (URLs end up in logs and histories).
    EXPECT_EQ(send(port(), method, path + "?token=" + kToken, {}, "{}", "application/json").status, 401)
        << method << " " << path;
    EXPECT_EQ(send(port(), method, path, {{"Authorization", std::string("Basic ") + kToken}}, "{}",
                   "application/json").status, 401);
  }
  EXPECT_GE(changes, 7) << "mode, recenter, jog, look, fixate, config, sim target at least";
  EXPECT_EQ(send(port(), "POST", "/api/recenter", bearer()).status, 200);
  EXPECT_EQ(send(port(), "POST", "/api/recenter", {{"Authorization", std::string("bearer  ") + kToken}}).status, 200);
  EXPECT_EQ(send(port(), "DELETE", "/api/status").status, 401) << "a method no route has is a change too";
}

TEST_F(TokenAccess, ViewingStaysOpenWithoutProtectViewing) {
  EXPECT_EQ(healthStatus(port()), 200);
  for (const char* path : {"/api/status", "/api/config", "/snapshot/left.jpg", "/", "/app.js",
                           "/api/openapi.json", "/metrics"}) {
    EXPECT_EQ(send(port(), "GET", path).status, 200) << path;
  }
  EXPECT_EQ(readMjpeg(port(), "/stream/left.mjpg", 1).parts.size(), 1u);
}

TEST_F(TokenAccess, TheTokenIsInNoAnswer) {
  const Sent config = send(port(), "GET", "/api/config");
  EXPECT_EQ(config.body["http"]["token"], "(set)");
  for (const char* path : {"/api/config", "/api/status", "/api/health", "/metrics", "/api/openapi.json"}) {
    EXPECT_EQ(send(port(), "GET", path).raw.find(kToken), std::string::npos) << path;
  }
  EXPECT_EQ(send(port(), "POST", "/api/recenter", bearer("wrong")).raw.find(kToken), std::string::npos);
  // A patch may not set it, nor does the echo of "(set)" become the token.
  const Sent patch = send(port(), "PATCH", "/api/config", bearer(), R"({"http":{"token":"mine"}})", "application/json");
  EXPECT_EQ(patch.status, 400);
  EXPECT_NE(patch.body["detail"].get<std::string>().find("http.token"), std::string::npos) << patch.raw;
  const Sent roundtrip = send(port(), "PATCH", "/api/config", bearer(), config.raw, "application/json");
  EXPECT_EQ(roundtrip.status, 200) << roundtrip.raw;
  EXPECT_EQ(send(port(), "POST", "/api/recenter", bearer()).status, 200) << "the token is still the real one";
  EXPECT_EQ(send(port(), "POST", "/api/recenter", bearer("(set)")).status, 403);
}

// The contract's order: Host, Origin, token, content type, body, state.
TEST_F(TokenAccess, ChecksRunInTheContractsOrder) {
  const std::string jog = R"({"joint":"pan","delta_deg":1})";
  // Host beats everything.
  Sent sent = send(port(), "POST", "/api/jog", {{"Host", "evil.example"}, {"Origin", "http://evil.example"}}, jog,
                   "text/plain");
  EXPECT_EQ(sent.status, 403);
  EXPECT_EQ(sent.body["error"], "unknown host");
  // Origin beats the token.
  sent = send(port(), "POST", "/api/jog", {{"Origin", "http://evil.example"}}, jog, "text/plain");
  EXPECT_EQ(sent.body["error"], "foreign origin");
  sent = send(port(), "POST", "/api/jog", with(bearer(), "Origin", "http://evil.example"), jog, "application/json");
  EXPECT_EQ(sent.status, 403) << "a token does not make a foreign page's request acceptable";
  EXPECT_EQ(sent.body["error"], "foreign origin");
  // The token beats the content type.
  sent = send(port(), "POST", "/api/jog", {}, jog, "text/plain");
  EXPECT_EQ(sent.status, 401);
  // The content type beats the body.
  sent = send(port(), "POST", "/api/jog", bearer(), "{not json", "text/plain");
  EXPECT_EQ(sent.status, 415);
  // The body beats the state: a bad body is 400 even in a mode that refuses jogs.
  ASSERT_EQ(send(port(), "PUT", "/api/mode", bearer(), R"({"mode":"geometric"})", "application/json").status, 200);
  sent = send(port(), "POST", "/api/jog", bearer(), "{not json", "application/json");
  EXPECT_EQ(sent.status, 400);
  // And last the state.
  sent = send(port(), "POST", "/api/jog", with(bearer(), "Origin", self(port())), jog, "application/json");
  EXPECT_EQ(sent.status, 409) << sent.raw;
}

TEST(ProtectedViewing, EveryGetButHealthNeedsTheTokenAlsoAsQueryOnStreams) {
  Config config = apiTestConfig();
  config.http.token = kToken;
  config.http.protect_viewing = true;
  auto app = startApp(config);
  const int port = app->port();
  const std::string t = std::string("token=") + kToken;
  for (const char* path : {"/api/status", "/api/config", "/api/events", "/snapshot/left.jpg", "/stream/left.mjpg",
                           "/", "/app.js", "/metrics", "/api/openapi.json", "/?action=snapshot"}) {
    const Sent sent = send(port, "GET", path);
    EXPECT_EQ(sent.status, 401) << path;
    EXPECT_EQ(sent.body["error"], "token required") << path << ": " << sent.raw;
  }
  EXPECT_EQ(healthStatus(port), 200) << "health stays open";
  EXPECT_EQ(send(port, "GET", "/api/status", bearer()).status, 200);
  EXPECT_EQ(send(port, "GET", "/api/status?" + t).status, 401) << "the query token is for streams only";
  const Sent snapshot = send(port, "GET", "/snapshot/left.jpg?" + t);
  EXPECT_EQ(snapshot.status, 200);
  EXPECT_EQ(snapshot.header("Content-Type"), "image/jpeg");
  EXPECT_EQ(send(port, "GET", "/snapshot/left.jpg?token=wrong").status, 403);
  EXPECT_EQ(send(port, "GET", "/?action=snapshot&eye=right&" + t).status, 200);
  const MjpegRead stream = readMjpeg(port, "/stream/right.mjpg?quality=50&" + t, 2);
  EXPECT_EQ(stream.status, 200);
  EXPECT_EQ(stream.parts.size(), 2u) << stream.error;
  EXPECT_EQ(readMjpeg(port, "/stream/right.mjpg", 1).status, 401);
  httplib::Client client("127.0.0.1", port);
  std::string events;
  client.Get("/api/events?" + t, [&](const char* data, std::size_t n) {
    events.append(data, n);
    return events.find("event: status") == std::string::npos;
  });
  EXPECT_NE(events.find("event: status"), std::string::npos);
  // A browser opening the dashboard without the token gets the page that asks for it.
  const Sent page = send(port, "GET", "/", {{"Accept", "text/html,application/xhtml+xml"}});
  EXPECT_EQ(page.status, 401);
  EXPECT_EQ(page.header("Content-Type").rfind("text/html", 0), 0u);
  EXPECT_NE(page.raw.find("token-form"), std::string::npos);
  EXPECT_NE(page.raw.find("data-reason=\"needed\""), std::string::npos);
  const Sent wrong = send(port, "GET", "/?token=nope", {{"Accept", "text/html"}});
  EXPECT_EQ(wrong.status, 403);
  EXPECT_NE(wrong.raw.find("data-reason=\"wrong\""), std::string::npos);
  const Sent dashboard = send(port, "GET", "/?" + t, {{"Accept", "text/html"}});
  EXPECT_EQ(dashboard.status, 200);
  EXPECT_NE(dashboard.raw.find("app.js"), std::string::npos);
  EXPECT_EQ(send(port, "GET", "/app.js?" + t).status, 200);
}

// The rate limit is for clients on other machines (the 429 itself: tests/unit/access_guard_test);
// a script on this machine driving the head in a tight loop is never refused.
TEST(RateLimit, LoopbackClientsAreNotLimited) {
  Config config = apiTestConfig();
  config.http.rate_limit_per_s = 0.001;
  config.http.rate_limit_burst = 3;
  auto app = startApp(config);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(send(app->port(), "POST", "/api/recenter").status, 200) << i;
  EXPECT_EQ(request(app->port(), "GET", "/api/health").body["checks"]["http"]["rate_limited"], 0);
}

}  // namespace
}  // namespace vergence::testing
