// Fuzz target: whole requests through the real server. The input is a request line's method and
// target, a newline, then the body; it is sent as a JSON request to the HTTP server the
// Application wires (every route area of server/api/*_routes.cpp, the access rules, httplib's
// routing and error answers) in-process, through HttpServer::serveOne on a memory stream, with
// no socket. Behind it runs the whole simulated head, stepped (sim.realtime false): the loop
// thread never starts; the target steps the loop after each change the server accepted, so its
// commands reach the servos, and a handler that waits for the loop (a calibration sample)
// steps it itself. Contract on every input:
//   - nothing escapes (serveOne lets an exception out of the guards, and it ends the run);
//   - the answer is 2xx, 3xx or 4xx, never 5xx, except those the contract names: 504 when a
//     calibration sample does not converge, 507 when the recordings' total cap is reached;
//   - every error answer is a JSON document {"error", "detail"};
//   - every servo target the simulated Maestro receives, decoded from its serial bytes, is 0
//     (pulses off) or within its joint's configured limits, on a channel of a configured joint.
// Long-lived answers (MJPEG streams, /api/events) never end by design and are skipped (their
// query parsing has fuzz_stream_query); a calibration procedure the server started is waited
// for, an experiment it started is deleted again, so that no job outlives its input.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <unistd.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "vergence/app/application.hpp"
#include "vergence/log/log.hpp"
#include "vergence/maestro/command_decoder.hpp"
#include "vergence/sim/simulated_rig.hpp"

using nlohmann::json;
using vergence::fuzz::isValidJsonText;

namespace {

// httplib's Stream over one request in memory and the answer written back.
class MemoryStream final : public httplib::Stream {
 public:
  explicit MemoryStream(std::string request) : request_(std::move(request)) {}
  bool is_readable() const override { return offset_ < request_.size(); }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, std::size_t size) override {
    const std::size_t n = std::min(size, request_.size() - offset_);
    request_.copy(ptr, n, offset_);
    offset_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, std::size_t size) override {
    answer_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 40000;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 8080;
  }
  socket_t socket() const override { return INVALID_SOCKET; }
  const std::string& answer() const { return answer_; }

 private:
  std::string request_;
  std::size_t offset_ = 0;
  std::string answer_;
};

struct Answer {
  int status = 0;
  std::string body;
};

Answer parseAnswer(const std::string& raw) {
  Answer answer;
  FUZZ_CHECK(raw.rfind("HTTP/1.1 ", 0) == 0 && raw.size() >= 12, "no HTTP answer: " + raw.substr(0, 80));
  answer.status = std::atoi(raw.c_str() + 9);
  const auto end_of_headers = raw.find("\r\n\r\n");
  FUZZ_CHECK(end_of_headers != std::string::npos, "an answer without the end of its headers");
  answer.body = raw.substr(end_of_headers + 4);
  return answer;
}

// The whole server once per process: the simulated head (stepped), the loop, the hub and the
// HTTP server with every route, state in a temporary folder of its own.
class Harness {
 public:
  Harness() : dir_(std::filesystem::temp_directory_path() / ("vergence-fuzz-routes-" + std::to_string(::getpid()))) {
    vergence::log::setSink([](std::string_view) {});  // refusals and guarded failures log
    std::filesystem::create_directories(dir_);
    config_.http.port = 0;
    config_.http.rate_limit_per_s = 0;  // thousands of changes a second are the point here
    config_.cameras.width = 160;        // small frames: a stepped cycle renders and detects
    config_.cameras.height = 120;
    config_.sim.realtime = false;
    config_.sim.target.motion = vergence::SimMotion::Fixed;
    config_.sim.target.position_mm = {0, 0, 600};
    config_.servos.on_exit = vergence::OnExit::Neutral;
    config_.state.dir = (dir_ / "state").string();
    app_ = std::make_unique<vergence::app::Application>(config_);
    auto* rig = dynamic_cast<vergence::sim::SimulatedRig*>(&app_->rig());
    FUZZ_CHECK(rig != nullptr, "the configuration did not make the simulated rig");
    rig->simulatedServos().maestro().setByteObserver(
        [this](std::span<const std::uint8_t> bytes) { checkServoBytes(bytes); });
    for (int i = 0; i < 3; ++i) app_->loop().step(1.0);  // the hub has a frame for snapshots
  }
  ~Harness() {
    app_.reset();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  Answer serve(const std::string& method, const std::string& target, std::string_view body) {
    std::string request = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
    if (!body.empty()) {
      request += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
    }
    request += "\r\n";
    request += body;
    MemoryStream stream(std::move(request));
    app_->http().serveOne(stream);
    return parseAnswer(stream.answer());
  }

  const vergence::api::Router& router() { return app_->http().router(); }
  vergence::app::Application& app() { return *app_; }

 private:
  void checkServoBytes(std::span<const std::uint8_t> bytes) {
    for (const auto& command : decoder_.feed(bytes)) {
      if (command.command != vergence::maestro::Command::SetTarget &&
          command.command != vergence::maestro::Command::SetMultipleTargets) {
        continue;
      }
      for (std::size_t i = 0; i < command.values.size(); ++i) {
        const int channel = command.channel + static_cast<int>(i);
        const int target = command.values[i];
        const auto joint = std::find_if(config_.servos.joints.begin(), config_.servos.joints.end(),
                                        [channel](const auto& j) { return j.channel == channel; });
        FUZZ_CHECK(joint != config_.servos.joints.end(), "a target on channel " + std::to_string(channel) +
                                                             ", which no joint uses");
        FUZZ_CHECK(target == 0 || (target >= joint->min_qus && target <= joint->max_qus),
                   "channel " + std::to_string(channel) + " got " + std::to_string(target) + " qus, outside [" +
                       std::to_string(joint->min_qus) + ", " + std::to_string(joint->max_qus) + "]");
      }
    }
  }

  std::filesystem::path dir_;
  vergence::Config config_;
  vergence::maestro::CommandDecoder decoder_;
  std::unique_ptr<vergence::app::Application> app_;
};

// Answers that never end: a stream's parts and the events come until the client leaves.
bool longLived(const vergence::api::Route* route, const std::string& target) {
  if (route == nullptr) return false;
  if (route->path == "/api/events" || route->path == "/stream/{view}.mjpg") return true;
  return route->path == "/" && target.find("action=stream") != std::string::npos;
}

bool allowedServerError(int status, const vergence::api::Route* route) {
  if (route == nullptr) return false;
  if (status == 504) return route->path == "/api/calibration/samples";  // did not converge in 20 s
  if (status == 507) return route->path == "/api/recordings";           // recordings.max_total_bytes
  return false;
}

void checkErrorDocument(const Answer& answer, const std::string& request) {
  FUZZ_CHECK(isValidJsonText(answer.body), request + ": an error answer that is not JSON: " + answer.body);
  const json document = json::parse(answer.body);
  FUZZ_CHECK(document.is_object() && document.contains("error") && document.contains("detail"),
             request + ": an error answer without error and detail: " + answer.body);
}

// Ends what an accepted request started, so that the next input meets an idle server.
void settle(Harness& harness, const vergence::api::Route* route, const std::string& method, const Answer& answer) {
  if (route == nullptr || answer.status < 200 || answer.status > 299 || method == "GET" || method == "HEAD") return;
  if (route->path == "/api/calibration/procedures/{name}") harness.app().calibration().waitProcedure();
  if (route->path == "/api/experiments") {
    const json started = json::parse(answer.body, nullptr, false);
    if (started.is_object() && started.contains("id") && started["id"].is_string()) {
      harness.serve("DELETE", "/api/experiments/" + started["id"].get<std::string>(), "");
    }
  }
  // The commands queued by the change reach the servos (and the byte check) in the next cycles.
  for (int i = 0; i < 2; ++i) harness.app().loop().step(1.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Harness harness;
  // "METHOD TARGET\nBODY"; without a space the line is a GET's target, without a newline no body.
  const std::string_view input = vergence::fuzz::asText(data, size);
  const auto newline = input.find('\n');
  const std::string_view line = input.substr(0, newline);
  const std::string_view body = newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1);
  const auto space = line.find(' ');
  const std::string method(space == std::string_view::npos ? "GET" : line.substr(0, space));
  const std::string target(space == std::string_view::npos ? line : line.substr(space + 1));
  // Bytes that would make another request line or header (httplib answers 400 to those, which
  // fuzz_router_path covers) are left out: each input is exactly one request.
  const auto breaks_framing = [](char c) { return c == '\r' || c == '\n' || c == ' ' || c == '\0'; };
  if (method.empty() || target.empty() || target[0] != '/' ||
      std::any_of(method.begin(), method.end(), breaks_framing) ||
      std::any_of(target.begin(), target.end(), breaks_framing)) {
    return 0;
  }
  const std::string path = httplib::detail::decode_url(target.substr(0, target.find('?')), false);
  const vergence::api::Route* route = harness.router().match(method, path);
  if (longLived(route, target)) return 0;

  const std::string request = method + " " + target;
  const Answer answer = harness.serve(method, target, body);
  FUZZ_CHECK(answer.status >= 200 && (answer.status < 500 || allowedServerError(answer.status, route)),
             request + ": answered " + std::to_string(answer.status) + ": " + answer.body.substr(0, 400));
  if (answer.status >= 400 && method != "HEAD") checkErrorDocument(answer, request);
  settle(harness, route, method, answer);
  return 0;
}
