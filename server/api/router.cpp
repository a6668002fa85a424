// Route registration: guarded handlers, 405 answers for the methods a path does not allow, and
// the lookup the access rules use before a request is routed.
#include "vergence/api/router.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "vergence/api/handler_guard.hpp"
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

const char* accessName(Access access) {
  switch (access) {
    case Access::Open: return "open";
    case Access::View: return "view";
    case Access::Change: return "change";
  }
  return "change";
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

Access Router::defaultAccess(const std::string& method) {
  return method == "GET" || method == "HEAD" ? Access::View : Access::Change;
}

void Router::add(Method method, const std::string& path, nlohmann::json operation,
                 httplib::Server::Handler handler, RouteOptions options) {
  if (method != Method::Get && (options.access != Access::View || options.token_in_query || options.login_page)) {
    // A change cannot be registered as open, nor take its token from a URL (URLs end up in logs).
    throw std::logic_error(std::string(methodName(method)) + " " + path + ": only GET routes may choose their access");
  }
  const Access access = method == Method::Get ? options.access : Access::Change;
  std::string pattern = options.pattern.empty() ? patternFromPath(path) : options.pattern;
  const std::string context = std::string(methodName(method)) + " " + path;
  httplib::Server::Handler guarded = guardHandler(context, std::move(handler), counters_);
  registerOn(server_, method, pattern, guarded);
  std::regex regex(pattern);
  routes_.push_back({method, path, std::move(pattern), std::move(operation), access, options.token_in_query,
                     options.login_page, std::move(regex), std::move(guarded)});
}

const Route* Router::match(const std::string& method, const std::string& path) const {
  const std::string wanted = method == "HEAD" ? "GET" : method;
  for (const Route& route : routes_) {
    if (wanted == methodName(route.method) && std::regex_match(path, route.regex)) return &route;
  }
  return nullptr;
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
      const std::string context = std::string(methodName(method)) + " " + pattern + " (405)";
      registerOn(server_, method, pattern,
                 guardHandler(context, [allow, method](const httplib::Request& req, httplib::Response& res) {
                   res.set_header("Allow", allow);
                   sendError(res, 405, "method not allowed",
                             std::string(methodName(method)) + " " + req.path + " is not allowed; use " + allow);
                 }, counters_));
    }
  }
}

}  // namespace vergence::api
