// The API tests' server and clients (see api_fixture.hpp).
#include "api/api_fixture.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>

namespace vergence::testing {

Config apiTestConfig() {
  Config config;
  config.http.bind = "127.0.0.1";
  config.http.port = 0;
  config.cameras.width = 320;
  config.cameras.height = 240;
  config.cameras.fps = 30;
  config.sim.realtime = true;
  config.sim.target.motion = SimMotion::Fixed;
  config.sim.target.position_mm = {0, 0, 600};
  config.servos.on_exit = OnExit::Neutral;
  return config;
}

namespace {
std::unique_ptr<app::Application> waitForFrame(std::unique_ptr<app::Application> app) {
  app->start();
  if (!app->hub().waitNewer(0, 20.0)) throw std::runtime_error("no frame from the simulated rig within 20 s");
  return app;
}
}  // namespace

std::unique_ptr<app::Application> startApp(const Config& config) {
  return waitForFrame(std::make_unique<app::Application>(config));
}

std::unique_ptr<app::Application> startApp(const Config& config, std::unique_ptr<rig::Rig> rig) {
  return waitForFrame(std::make_unique<app::Application>(config, std::move(rig)));
}

JsonReply request(int port, const std::string& method, const std::string& path,
                  const std::optional<std::string>& body) {
  httplib::Client client("127.0.0.1", port);
  // A calibration sample may take its 20 s to converge and a few more for its pan steps.
  client.set_read_timeout(30, 0);
  httplib::Request req;
  req.method = method;
  req.path = path;
  if (body) {
    req.body = *body;
    req.set_header("Content-Type", "application/json");
  }
  JsonReply reply;
  const httplib::Result result = client.send(req);
  if (!result) {
    reply.status = -1;
    reply.raw = httplib::to_string(result.error());
    return reply;
  }
  reply.status = result->status;
  reply.headers = result->headers;
  reply.raw = result->body;
  reply.body = nlohmann::json::parse(result->body, nullptr, false);
  return reply;
}

JsonReply request(int port, const std::string& method, const std::string& path, const nlohmann::json& body) {
  return request(port, method, path, std::optional<std::string>(body.dump()));
}

namespace {

// Parses whole parts off the front of `buffer`; false on a framing error (named in `read`).
bool takeParts(std::string& buffer, MjpegRead& read, std::size_t wanted,
               const std::function<void(const MjpegPart&)>& on_part) {
  const std::string boundary = "--vergenceframe\r\n";
  while (read.parts.size() < wanted) {
    if (buffer.size() < boundary.size()) return true;
    if (buffer.compare(0, boundary.size(), boundary) != 0) {
      read.error = "part does not start with the boundary line: " + buffer.substr(0, 40);
      return false;
    }
    const auto end_of_headers = buffer.find("\r\n\r\n");
    if (end_of_headers == std::string::npos) return true;
    MjpegPart part;
    std::size_t pos = boundary.size();
    while (pos < end_of_headers) {
      const auto eol = buffer.find("\r\n", pos);
      const std::string line = buffer.substr(pos, eol - pos);
      pos = eol + 2;
      const auto colon = line.find(": ");
      const std::string name = line.substr(0, colon), value = line.substr(colon + 2);
      if (name == "Content-Type") part.content_type = value;
      if (name == "Content-Length") part.content_length = std::stoul(value);
      if (name == "X-Timestamp") part.timestamp = std::stod(value);
    }
    const std::size_t body_start = end_of_headers + 4;
    if (buffer.size() < body_start + part.content_length + 2) return true;
    part.jpeg = buffer.substr(body_start, part.content_length);
    if (buffer.compare(body_start + part.content_length, 2, "\r\n") != 0) {
      read.error = "part is not followed by CRLF (Content-Length wrong?)";
      return false;
    }
    buffer.erase(0, body_start + part.content_length + 2);
    read.parts.push_back(std::move(part));
    if (on_part) on_part(read.parts.back());
  }
  return true;
}

}  // namespace

MjpegRead readMjpeg(int port, const std::string& path, std::size_t parts,
                    const std::function<void(const MjpegPart&)>& on_part) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  MjpegRead read;
  std::string buffer;
  auto result = client.Get(
      path,
      [&](const httplib::Response& response) {
        read.status = response.status;
        read.content_type = response.get_header_value("Content-Type");
        return true;
      },
      [&](const char* data, std::size_t length) {
        if (read.head.size() < 64) read.head.append(data, std::min<std::size_t>(length, 64 - read.head.size()));
        buffer.append(data, length);
        if (read.status != 200) return true;
        return takeParts(buffer, read, parts, on_part) && read.parts.size() < parts;
      });
  if (result && read.status == 0) read.status = result->status;
  if (read.status != 200) read.head = buffer;
  return read;
}

cv::Mat decodeJpeg(const std::string& bytes) {
  const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
  return cv::imdecode(data, cv::IMREAD_COLOR);
}

bool waitForStatus(int port, const std::function<bool(const nlohmann::json&)>& predicate, int attempts) {
  for (int i = 0; i < attempts; ++i) {
    const JsonReply reply = request(port, "GET", "/api/status");
    if (reply.status == 200 && predicate(reply.body)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace vergence::testing
