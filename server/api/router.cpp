// Route registration with 405 answers for the methods a path does not allow.
#include "vergence/api/router.hpp"

#include <algorithm>
#include <map>

#include "vergence/api/http_json.hpp"

namespace vergence::api {
namespace {

constexpr Method kMethods[] = {Method::Get, Method::Post, Method::Put, Method::Patch, Method::Delete};

void registerOn(httplib::Server& server, Method method, const std::string& pattern,
                httplib::Server::Handler handler) {
  switch (method) {
    case Method::Get: server.Get(pattern, std::move(handler)); break;
    case Method::Post: server.Post(pattern, std::move(handler)); break;
    case Method::Put: server.Put(pattern, std::move(handler)); break;
    case Method::Patch: server.Patch(pattern, std::move(handler)); break;
    case Method::Delete: server.Delete(pattern, std::move(handler)); break;
  }
}

}  // namespace

const char* methodName(Method method) {
  switch (method) {
    case Method::Get: return "GET";
    case Method::Post: return "POST";
    case Method::Put: return "PUT";
    case Method::Patch: return "PATCH";
    case Method::Delete: return "DELETE";
  }
  return "GET";
}

std::string Router::patternFromPath(const std::string& path) {
  std::string pattern;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '{') {
      i = path.find('}', i);
      pattern += "([^/]+?)";
    } else if (std::string_view(".+*?()[]|^$\\").find(c) != std::string_view::npos) {
      pattern += '\\';
      pattern += c;
    } else {
      pattern += c;
    }
  }
  return pattern;
}

void Router::add(Method method, const std::string& path, nlohmann::json operation,
                 httplib::Server::Handler handler, std::string pattern) {
  if (pattern.empty()) pattern = patternFromPath(path);
  registerOn(server_, method, pattern, std::move(handler));
  routes_.push_back({method, path, pattern, std::move(operation)});
}

void Router::finish() {
  // Patterns in registration order, so an earlier, more specific path keeps its Allow list.
  std::vector<std::string> order;
  std::map<std::string, std::vector<Method>> allowed;
  for (const Route& route : routes_) {
    if (!allowed.contains(route.pattern)) order.push_back(route.pattern);
    allowed[route.pattern].push_back(route.method);
  }
  for (const std::string& pattern : order) {
    const std::vector<Method>& methods = allowed[pattern];
    std::string allow;
    for (Method m : methods) {
      allow += (allow.empty() ? "" : ", ") + std::string(methodName(m));
      if (m == Method::Get) allow += ", HEAD";
    }
    for (Method method : kMethods) {
      if (std::find(methods.begin(), methods.end(), method) != methods.end()) continue;
      registerOn(server_, method, pattern, [allow, method](const httplib::Request& req, httplib::Response& res) {
        res.set_header("Allow", allow);
        sendError(res, 405, "method not allowed",
                  std::string(methodName(method)) + " " + req.path + " is not allowed; use " + allow);
      });
    }
  }
}

}  // namespace vergence::api
