// Routes as each area registers them: the handler, its OpenAPI operation, and the methods a
// path allows, so that other methods answer 405 with Allow and /api/openapi.json lists them all.
#pragma once

#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace vergence::api {

enum class Method { Get, Post, Put, Patch, Delete };
const char* methodName(Method method);

struct Route {
  Method method;
  std::string path;     // OpenAPI form: /stream/{view}.mjpg
  std::string pattern;  // the regex cpp-httplib matches
  nlohmann::json operation;  // OpenAPI operation object (summary, parameters, responses, ...)
};

class Router {
 public:
  explicit Router(httplib::Server& server) : server_(server) {}

  // `pattern` empty: made from `path`, each {name} matching one path segment part.
  void add(Method method, const std::string& path, nlohmann::json operation,
           httplib::Server::Handler handler, std::string pattern = {});
  // Installs the 405 answers for the methods no route of a path has. Call once, last.
  void finish();

  const std::vector<Route>& routes() const { return routes_; }
  static std::string patternFromPath(const std::string& path);

 private:
  httplib::Server& server_;
  std::vector<Route> routes_;
};

}  // namespace vergence::api
