// A whole server (simulated rig, real loop, real HTTP) on an ephemeral loopback port, and the
// small clients the API tests need: JSON requests and an MJPEG part reader.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "vergence/app/application.hpp"
#include "vergence/config/config.hpp"

namespace vergence::testing {

// The simulated rig in real time, small frames, a still target 600 mm ahead, port 0.
Config apiTestConfig();

// Starts an Application and waits (bounded) for its first published frame.
std::unique_ptr<app::Application> startApp(const Config& config);
std::unique_ptr<app::Application> startApp(const Config& config, std::unique_ptr<rig::Rig> rig);

// One server for a whole test suite (ctest runs each test in a process of its own anyway).
class SharedServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { app_ = startApp(apiTestConfig()); }
  static void TearDownTestSuite() { app_.reset(); }
  static int port() { return app_->port(); }
  static inline std::unique_ptr<app::Application> app_;
};

struct JsonReply {
  int status = 0;
  nlohmann::json body;
  httplib::Headers headers;
  std::string raw;
};

JsonReply request(int port, const std::string& method, const std::string& path,
                  const std::optional<std::string>& body = std::nullopt);
JsonReply request(int port, const std::string& method, const std::string& path, const nlohmann::json& body);

struct MjpegPart {
  std::string content_type;
  std::size_t content_length = 0;
  std::optional<double> timestamp;
  std::string jpeg;
};

struct MjpegRead {
  int status = 0;
  std::string content_type;  // of the response
  std::string head;          // the first bytes of the body as received
  std::vector<MjpegPart> parts;
  std::string error;         // framing problem, empty when the parts parsed cleanly
};

// Reads `parts` whole parts from a stream URL path, then hangs up; `on_part` sees each part
// as it completes (on the reading thread).
MjpegRead readMjpeg(int port, const std::string& path, std::size_t parts,
                    const std::function<void(const MjpegPart&)>& on_part = {});

cv::Mat decodeJpeg(const std::string& bytes);

// Polls `predicate` on the status until it holds or `attempts` polls of 50 ms have passed.
bool waitForStatus(int port, const std::function<bool(const nlohmann::json&)>& predicate, int attempts = 200);

}  // namespace vergence::testing
