// /api/openapi.json is honest: every registered route is in it, and every documented
// operation answers (no 404 or 405) on the simulated rig.
#include <regex>

#include <gtest/gtest.h>

#include "api/api_fixture.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

// A concrete URL for a documented path: each {name} replaced by its first enum value (or its
// first example, for an id the server makes: the paths come sorted, so POST /api/experiments
// has made experiment 1 before /api/experiments/{id} is tried).
std::string concretePath(const std::string& path, const json& operation) {
  std::string result = path;
  for (const json& parameter : operation.value("parameters", json::array())) {
    if (parameter["in"] != "path") continue;
    const std::string placeholder = "{" + parameter["name"].get<std::string>() + "}";
    const json& schema = parameter["schema"];
    const std::string value = schema.contains("enum") ? schema["enum"][0] : schema["examples"][0];
    result.replace(result.find(placeholder), placeholder.size(), value);
  }
  return result;
}

// A body that is valid for the operation, so it answers with its real route, not a 400.
std::optional<std::string> exampleBody(const std::string& method, const std::string& path) {
  if (method == "put" && path == "/api/mode") return R"({"mode": "manual"})";
  if (method == "post" && path == "/api/jog") return R"({"joint": "pan", "delta_deg": 0.5})";
  if (method == "post" && path == "/api/look") return R"({"point_mm": {"x": 0, "y": 0, "z": 700}})";
  if (method == "patch" && path == "/api/config") return R"({"control": {"converge_tolerance_px": 2.0}})";
  if (method == "put" && path == "/api/sim/target") return R"({"position_mm": {"x": 0, "y": 0, "z": 600}})";
  if (method == "post" && path == "/api/experiments") return R"({"samples": 1, "distances_cm": [60]})";
  return std::nullopt;
}

class OpenApi : public SharedServerTest {};

TEST_F(OpenApi, IsOpenApi31) {
  const JsonReply reply = request(app_->port(), "GET", "/api/openapi.json");
  ASSERT_EQ(reply.status, 200);
  EXPECT_EQ(reply.body["openapi"], "3.1.0");
  EXPECT_TRUE(reply.body["info"]["title"].is_string());
  EXPECT_TRUE(reply.body["components"]["schemas"].contains("Error"));
}

TEST_F(OpenApi, EveryRouteIsDocumented) {
  const json paths = request(app_->port(), "GET", "/api/openapi.json").body["paths"];
  ASSERT_FALSE(app_->http().router().routes().empty());
  for (const api::Route& route : app_->http().router().routes()) {
    std::string method = api::methodName(route.method);
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    ASSERT_TRUE(paths.contains(route.path)) << route.path;
    EXPECT_TRUE(paths[route.path].contains(method)) << method << " " << route.path;
    EXPECT_TRUE(paths[route.path][method].contains("summary")) << route.path;
  }
  for (const char* contract_path : {"/api/status", "/api/mode", "/api/recenter", "/api/jog", "/api/events",
                                    "/stream/{view}.mjpg", "/snapshot/{view}.jpg", "/api/look", "/api/config",
                                    "/api/health", "/metrics", "/api/sim", "/api/sim/target"}) {
    EXPECT_TRUE(paths.contains(contract_path)) << contract_path;
  }
}

TEST_F(OpenApi, EveryDocumentedOperationAnswers) {
  ASSERT_EQ(request(app_->port(), "PUT", "/api/mode", json{{"mode", "manual"}}).status, 200);
  const json paths = request(app_->port(), "GET", "/api/openapi.json").body["paths"];
  int checked = 0;
  for (const auto& [path, item] : paths.items()) {
    for (const auto& [method, operation] : item.items()) {
      const std::string url = concretePath(path, operation);
      std::string upper = method;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      int status = 0;
      std::string detail;
      if (url.rfind("/stream/", 0) == 0 || url == "/api/events") {
        httplib::Client client("127.0.0.1", app_->port());
        client.Get(url, [&](const httplib::Response& r) { status = r.status; return false; },
                   [](const char*, std::size_t) { return false; });
      } else {
        const JsonReply reply = request(app_->port(), upper, url, exampleBody(method, path));
        status = reply.status;
        if (reply.body.is_object() && reply.body.contains("detail")) detail = reply.body["detail"].dump();
      }
      // A 404 only where the operation documents one (a recording that is not there), and
      // never httplib's own "no route".
      if (status == 404 && operation["responses"].contains("404")) {
        EXPECT_EQ(detail.find("no route"), std::string::npos) << upper << " " << url;
      } else {
        EXPECT_NE(status, 404) << upper << " " << url;
      }
      EXPECT_NE(status, 405) << upper << " " << url;
      // A 5xx only where the operation documents it (fixate without a face: 503).
      if (status >= 500) {
        EXPECT_TRUE(operation["responses"].contains(std::to_string(status))) << upper << " " << url << " " << status;
      }
      EXPECT_GT(status, 0) << upper << " " << url;
      ++checked;
    }
  }
  EXPECT_GE(checked, 18);
}

}  // namespace
}  // namespace vergence::testing
