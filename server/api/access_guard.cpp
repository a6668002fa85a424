// The access rules, in the contract's order, with JSON refusals that say what to do.
#include "vergence/api/access_guard.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vergence/api/access_rules.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/socket_stream.hpp"
#include "vergence/config/access_token.hpp"

namespace vergence::api {
namespace {

// An entry without a scheme (host[:port]) stands for both http and https.
std::vector<std::string> canonicalOrigins(const std::vector<std::string>& configured) {
  std::vector<std::string> out;
  for (const std::string& text : configured) {
    const bool has_scheme = text.find("://") != std::string::npos;
    for (const char* scheme : {"http://", "https://"}) {
      if (const auto origin = access::parseOrigin(has_scheme ? text : scheme + text)) {
        out.push_back(access::canonicalOrigin(*origin));
      }
      if (has_scheme) break;
    }
  }
  return out;
}

bool contains(const std::vector<std::string>& list, const std::string& value) {
  return std::find(list.begin(), list.end(), value) != list.end();
}

bool hasBody(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string length = req.get_header_value("Content-Length");
  return !length.empty() && std::strtoull(length.c_str(), nullptr, 10) > 0;
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The token page for a browser that opened a protected dashboard without (the right) token.
std::optional<std::string> loginPage(const std::string& web_root, const std::string& reason) {
  std::ifstream in(std::filesystem::path(web_root) / "token.html", std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  std::string page = text.str();
  for (auto at = page.find("{{reason}}"); at != std::string::npos; at = page.find("{{reason}}", at)) {
    page.replace(at, 10, reason);
  }
  return page;
}

}  // namespace

std::string AccessGuard::machineName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return {};
  return name;
}

AccessGuard::AccessGuard(const HttpConfig& http, const Router& router, RequestCounters& counters,
                         std::string machine_name, std::string web_root)
    : token_(http.token),
      protect_viewing_(http.protect_viewing),
      host_names_(access::allowedHostNames(machine_name, http.allowed_hosts)),
      allowed_origins_(canonicalOrigins(http.allowed_origins)),
      cors_origins_(canonicalOrigins(http.cors_origins)),
      router_(router),
      counters_(counters),
      web_root_(std::move(web_root)),
      limiter_(http.rate_limit_per_s, http.rate_limit_burst) {}

bool AccessGuard::corsOrigin(const std::string& origin_text) const {
  const auto origin = access::parseOrigin(origin_text);
  return origin && contains(cors_origins_, access::canonicalOrigin(*origin));
}

bool AccessGuard::originAllowed(const std::string& origin_text, const std::string& host_text) const {
  const auto origin = access::parseOrigin(origin_text);  // "null" and garbage: foreign
  if (!origin) return false;
  if (const auto host = access::parseAuthority(host_text); host && access::sameOrigin(*origin, *host)) return true;
  const std::string canonical = access::canonicalOrigin(*origin);
  return contains(allowed_origins_, canonical) || contains(cors_origins_, canonical);
}

void AccessGuard::refuse(const httplib::Request& req, httplib::Response& res, int status, const std::string& error,
                         const std::string& detail, bool login_page) {
  if (status == 429) {
    counters_.rateLimited();
  } else {
    counters_.accessRefused();
  }
  // The body, if any, is left unread: it must not be read as the connection's next request.
  if (hasBody(req)) {
    res.set_header("Connection", "close");
    closeConnectionAfterAnswer();
  }
  if (login_page && req.method == "GET" && req.get_header_value("Accept").find("text/html") != std::string::npos) {
    if (const auto page = loginPage(web_root_, status == 401 ? "needed" : "wrong")) {
      res.status = status;
      res.set_header("Cache-Control", "no-store");
      res.set_content(*page, "text/html; charset=utf-8");
      return;
    }
  }
  sendError(res, status, error, detail);
}

httplib::Server::HandlerResponse AccessGuard::check(const httplib::Request& req, httplib::Response& res) {
  using Result = httplib::Server::HandlerResponse;
  // 1. Host: a DNS name that is not one of ours is DNS rebinding, on every request.
  const std::string host_text = req.get_header_value("Host");
  if (!host_text.empty()) {
    const auto host = access::parseAuthority(host_text);
    if (!host) {
      refuse(req, res, 400, "bad host", "the Host header \"" + host_text + "\" is not a host or host:port", false);
      return Result::Handled;
    }
    if (!access::hostAllowed(*host, host_names_)) {
      refuse(req, res, 403, "unknown host",
             "Host \"" + host->host + "\" is not a name of this server; add it to http.allowed_hosts if it is", false);
      return Result::Handled;
    }
  }
  const Route* route = router_.match(req.method, req.path);
  const Access route_access = route != nullptr ? route->access : Router::defaultAccess(req.method);
  const std::string origin = req.get_header_value("Origin");
  if (!origin.empty() && corsOrigin(origin)) {
    res.set_header("Access-Control-Allow-Origin", origin);
    res.set_header("Vary", "Origin");
    if (req.method == "OPTIONS") {  // a preflight: no token needed to ask what is allowed
      res.status = 204;
      res.set_header("Access-Control-Allow-Methods", "GET, HEAD, POST, PUT, PATCH, DELETE");
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type");
      res.set_header("Access-Control-Max-Age", "600");
      return Result::Handled;
    }
  }
  // 2. Origin: a page of another site may not change anything, token or not.
  if (route_access == Access::Change && !origin.empty() && !originAllowed(origin, host_text)) {
    refuse(req, res, 403, "foreign origin",
           "Origin " + origin + " is not this server (Host " + host_text +
               "): a page of another site may not change anything; list it in http.allowed_origins to allow it",
           false);
    return Result::Handled;
  }
  // 3. The token: for every change once one is set; for viewing too with http.protect_viewing.
  const bool needs_token = !token_.empty() && (route_access == Access::Change || (route_access == Access::View && protect_viewing_));
  if (needs_token) {
    const bool login = route != nullptr && route->login_page;
    std::optional<std::string> given;
    const std::string authorization = req.get_header_value("Authorization");
    if (!authorization.empty()) given = access::bearerToken(authorization);
    if (!given && route != nullptr && route->token_in_query && req.has_param("token")) {
      given = req.get_param_value("token");
    }
    if (!given) {
      res.set_header("WWW-Authenticate", "Bearer realm=\"vergence\"");
      refuse(req, res, 401, "token required",
             authorization.empty() ? "this server needs its access token: send Authorization: Bearer <token>" +
                                         std::string(route != nullptr && route->token_in_query ? " or ?token=<token>" : "")
                                   : "the Authorization header must be Bearer <token>",
             login);
      return Result::Handled;
    }
    if (!access::constantTimeEquals(*given, token_)) {
      refuse(req, res, 403, "wrong token", "the access token given is not this server's", login);
      return Result::Handled;
    }
  }
  // 4. The body's type: only JSON (a form or text/plain is what a page elsewhere could send).
  const std::string content_type = req.get_header_value("Content-Type");
  if (hasBody(req) && !content_type.empty() && !access::isJsonContentType(content_type)) {
    refuse(req, res, 415, "unsupported media type",
           "Content-Type \"" + content_type + "\" is not application/json", false);
    return Result::Handled;
  }
  // 5. The rate of changes, per client address on another machine. This machine's own clients
  // (scripts, test rigs driving the head in a tight loop) are not limited: they could reach the
  // serial port as easily.
  if (route_access == Access::Change && limiter_.enabled() && !isLoopbackBind(req.remote_addr)) {
    const RateLimiter::Decision decision = limiter_.take(req.remote_addr, nowSeconds());
    if (!decision.allowed) {
      res.set_header("Retry-After", std::to_string(std::max(1, static_cast<int>(std::ceil(decision.retry_after_s)))));
      std::ostringstream detail;
      detail << "more than " << limiter_.perSecond() << " changes per second from " << req.remote_addr
             << " (http.rate_limit_per_s); try again shortly";
      refuse(req, res, 429, "too many requests", detail.str(), false);
      return Result::Handled;
    }
  }
  return Result::Unhandled;
}

}  // namespace vergence::api
