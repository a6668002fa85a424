// Fuzz target: a request line's method and target as the router sees them. The target's path is
// decoded as httplib decodes it (so "/%c0%ae" arrives as the bytes C0 AE, not UTF-8), then looked
// up in the server's route table (every path and pattern the route areas register, copied here:
// registering the real areas needs the whole running server). Contract: nothing throws; a path
// parameter never holds a '/', and a dashboard file name is a plain name (no way out of the web
// root); a handler that throws with the path in its message is answered 500 by the guard; the
// 404 and 405 documents the server makes always dump and parse back as JSON (issue 10: an
// invalid UTF-8 path quoted into the 404 made dump() throw and ended the server).
// Inputs run up to httplib's URI limit (8 KiB, 414 beyond): the route patterns go through
// libstdc++'s recursive std::regex, which overflows an 8 MiB stack on a segment of ~50 KB, so
// that limit is what keeps the router safe (corpus: uri-limit-long-parameter).
#include <cstdint>
#include <regex>
#include <stdexcept>
#include <string>
#include <string_view>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/router.hpp"
#include "vergence/log/log.hpp"

using vergence::api::Method;
using vergence::api::Route;
using vergence::api::Router;
using vergence::api::RouteOptions;
using vergence::fuzz::isValidJsonText;

namespace {

constexpr const char* kDashboardFilePattern = R"(/([A-Za-z0-9_-]+\.(?:html|js|css|svg|png|ico)))";

struct TableEntry {
  Method method;
  const char* path;
  const char* pattern = "";
};

// The registrations of server/api/*_routes.cpp, in their order (static routes last but one).
constexpr TableEntry kRoutes[] = {
    {Method::Post, "/api/calibration/samples"}, {Method::Post, "/api/calibration/solve"},
    {Method::Post, "/api/calibration/procedures/{name}"}, {Method::Get, "/api/calibration"},
    {Method::Delete, "/api/calibration"}, {Method::Get, "/api/config"}, {Method::Patch, "/api/config"},
    {Method::Get, "/api/status"}, {Method::Put, "/api/mode"}, {Method::Post, "/api/recenter"},
    {Method::Post, "/api/jog"}, {Method::Post, "/api/look"}, {Method::Post, "/api/fixate"},
    {Method::Get, "/api/depth"}, {Method::Get, "/api/events"}, {Method::Get, "/api/experiments"},
    {Method::Post, "/api/experiments"}, {Method::Get, "/api/experiments/{id}"},
    {Method::Delete, "/api/experiments/{id}"}, {Method::Post, "/api/experiments/{id}/next"},
    {Method::Get, "/api/experiments/{id}/{figure}.svg"}, {Method::Get, "/api/health"},
    {Method::Get, "/metrics"}, {Method::Get, "/api/openapi.json"}, {Method::Get, "/api/recordings"},
    {Method::Post, "/api/recordings"}, {Method::Delete, "/api/recordings/current"},
    {Method::Get, "/api/recordings/{id}"}, {Method::Delete, "/api/recordings/{id}"},
    {Method::Get, "/api/sim"}, {Method::Put, "/api/sim/target"},
    {Method::Get, "/{file}", kDashboardFilePattern}, {Method::Get, "/stream/{view}.mjpg"},
    {Method::Get, "/snapshot/{view}.jpg"}, {Method::Get, "/"},
};

// Each handler throws with what it matched, as a handler whose error quotes the path would.
struct Table {
  httplib::Server server;
  Router router{server};
  Table() {
    vergence::log::setSink([](std::string_view) {});  // the guard logs every failure
    for (const TableEntry& entry : kRoutes) {
      RouteOptions options;
      if (*entry.pattern != '\0') options.withPattern(entry.pattern);
      router.add(entry.method, entry.path, nlohmann::json::object(),
                 [](const httplib::Request& req, httplib::Response&) {
                   throw std::runtime_error("cannot serve " + req.path);
                 },
                 options);
    }
    router.finish();
  }
};

void checkErrorDocument(const httplib::Response& res, int status) {
  FUZZ_CHECK(res.status == status, "status " + std::to_string(res.status) + ", not " + std::to_string(status));
  FUZZ_CHECK(isValidJsonText(res.body), "an error document that is not JSON: " + res.body);
}

void checkRouted(const Route& route, const std::string& method, const std::string& path) {
  httplib::Request req;
  req.method = method;
  req.path = path;
  FUZZ_CHECK(std::regex_match(req.path, req.matches, route.regex), "match() gave a route whose pattern fails");
  for (std::size_t i = 1; i < req.matches.size(); ++i) {
    const std::string parameter = req.matches[i];
    FUZZ_CHECK(parameter.find('/') == std::string::npos, "a path parameter holds a '/': " + parameter);
  }
  if (route.pattern == kDashboardFilePattern) {
    const std::string name = req.matches[1];
    FUZZ_CHECK(!name.empty() && name.find("..") == std::string::npos, "a dashboard file that is no plain name");
  }
  httplib::Response res;
  route.handler(req, res);  // guarded: the throw above must come back as a 500 document
  checkErrorDocument(res, 500);
}

// What the server's error handler (http_server.cpp) and Router::finish answer for no route.
void checkUnrouted(const std::string& method, const std::string& path) {
  httplib::Response not_found;
  vergence::api::sendError(not_found, 404, "not found", "no route for " + method + " " + path);
  checkErrorDocument(not_found, 404);
  httplib::Response not_allowed;
  vergence::api::sendError(not_allowed, 405, "method not allowed", method + " " + path + " is not allowed; use GET");
  checkErrorDocument(not_allowed, 405);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Table table;
  // "METHOD target" on one line, as a request line starts; a lone target is a GET.
  const std::string_view input = vergence::fuzz::asText(data, size);
  const auto space = input.find(' ');
  const std::string fuzzed_method(space == std::string_view::npos ? "GET" : input.substr(0, space));
  const std::string_view target = space == std::string_view::npos ? input : input.substr(space + 1);
  const std::string path = httplib::detail::decode_url(std::string(target.substr(0, target.find('?'))), false);

  for (const std::string& method : {fuzzed_method, std::string("GET"), std::string("HEAD"), std::string("POST"),
                                    std::string("PUT"), std::string("PATCH"), std::string("DELETE")}) {
    if (const Route* route = table.router.match(method, path)) {
      checkRouted(*route, method, path);
    } else {
      FUZZ_CHECK(Router::defaultAccess(method) ==
                     (method == "GET" || method == "HEAD" ? vergence::api::Access::View : vergence::api::Access::Change),
                 "an unrouted change that does not need the token");
      checkUnrouted(method, path);
    }
  }
  return 0;
}
