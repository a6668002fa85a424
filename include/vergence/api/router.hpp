// Routes as each area registers them: the handler, its OpenAPI operation, the methods a path
// allows (other methods answer 405 with Allow) and who may call it. Access is a property of the
// registration: every route that is not a GET is a change (it needs the token whenever one is
// set), so a route added later is protected without anyone remembering to protect it.
#pragma once

#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "vergence/api/request_counters.hpp"

namespace vergence::api {

enum class Method { Get, Post, Put, Patch, Delete };
const char* methodName(Method method);

// Open: never needs the token (health checks). View: needs it only with http.protect_viewing.
// Change: needs it whenever a token is set; Origin and Content-Type are checked too.
enum class Access { Open, View, Change };
const char* accessName(Access access);

struct RouteOptions {
  std::string pattern;            // empty: made from the path, each {name} one path segment part
  Access access = Access::View;   // GET routes only: Open or View; other methods are always Change
  bool token_in_query = false;    // GET only: ?token= accepted too (players and <img> send no headers)
  bool login_page = false;        // GET only: a browser without the token gets the token page

  RouteOptions& withPattern(std::string regex) {
    pattern = std::move(regex);
    return *this;
  }
  RouteOptions& open() {
    access = Access::Open;
    return *this;
  }
  RouteOptions& tokenInQuery() {
    token_in_query = true;
    return *this;
  }
  RouteOptions& loginPage() {
    login_page = true;
    return *this;
  }
};

struct Route {
  Method method;
  std::string path;     // OpenAPI form: /stream/{view}.mjpg
  std::string pattern;  // the regex cpp-httplib matches
  nlohmann::json operation;  // OpenAPI operation object (summary, parameters, responses, ...)
  Access access = Access::View;
  bool token_in_query = false;
  bool login_page = false;
  std::regex regex;
  httplib::Server::Handler handler;  // as registered, guarded (the fuzz targets call it directly)
};

class Router {
 public:
  // Failures of the handlers are counted in `counters` (may be null in tests).
  explicit Router(httplib::Server& server, RequestCounters* counters = nullptr)
      : server_(server), counters_(counters) {}

  // Every handler runs guarded: an exception is logged, counted and answered 500 JSON.
  void add(Method method, const std::string& path, nlohmann::json operation, httplib::Server::Handler handler,
           RouteOptions options = {});
  // Installs the 405 answers for the methods no route of a path has. Call once, last.
  void finish();

  const std::vector<Route>& routes() const { return routes_; }
  // The route a request goes to (HEAD as GET), or null (it will be a 404 or a 405).
  const Route* match(const std::string& method, const std::string& path) const;
  // What a request needs when no route matches it: GET and HEAD view, everything else changes.
  static Access defaultAccess(const std::string& method);
  static std::string patternFromPath(const std::string& path);

 private:
  httplib::Server& server_;
  RequestCounters* counters_;
  std::vector<Route> routes_;
};

}  // namespace vergence::api
