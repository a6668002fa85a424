// Header parsing and comparisons for the access rules; no state, no I/O.
#include "vergence/api/access_rules.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace vergence::api::access {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

bool isIpv4(const std::string& host) {
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1;
}

bool isIpv6(const std::string& host) {
  in6_addr address{};
  return inet_pton(AF_INET6, host.c_str(), &address) == 1;
}

// Letters, digits, '-', '_' and dots: what a DNS name (or a NetBIOS-ish machine name) holds.
bool isHostName(std::string_view host) {
  if (host.empty() || host.size() > 253) return false;
  return std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
  });
}

std::optional<int> parsePort(std::string_view text) {
  if (text.empty() || text.size() > 5) return std::nullopt;
  int port = 0;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    port = port * 10 + (c - '0');
  }
  if (port > 65535) return std::nullopt;
  return port;
}

}  // namespace

std::optional<Authority> parseAuthority(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  Authority authority;
  std::string_view host = text;
  if (text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    host = text.substr(1, close - 1);
    const std::string_view rest = text.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      authority.port = parsePort(rest.substr(1));
      if (!authority.port) return std::nullopt;
    }
    authority.host = lower(host);
    if (!isIpv6(authority.host)) return std::nullopt;
    authority.ip_literal = true;
    return authority;
  }
  if (std::count(text.begin(), text.end(), ':') > 1) {
    // An IPv6 address without brackets: not what RFC 7230 asks for, but unambiguous enough.
    authority.host = lower(text);
    if (!isIpv6(authority.host)) return std::nullopt;
    authority.ip_literal = true;
    return authority;
  }
  if (const auto colon = text.find(':'); colon != std::string_view::npos) {
    host = text.substr(0, colon);
    authority.port = parsePort(text.substr(colon + 1));
    if (!authority.port) return std::nullopt;
  }
  authority.host = lower(host);
  if (!authority.host.empty() && authority.host.back() == '.') authority.host.pop_back();
  if (!isHostName(authority.host)) return std::nullopt;
  authority.ip_literal = isIpv4(authority.host);
  return authority;
}

std::vector<std::string> allowedHostNames(const std::string& machine_name, const std::vector<std::string>& configured) {
  std::vector<std::string> names{"localhost"};
  if (!machine_name.empty()) {
    const std::string full = lower(machine_name);
    names.push_back(full);
    const std::string label = full.substr(0, full.find('.'));
    names.push_back(label);
    names.push_back(label + ".local");
  }
  for (const std::string& name : configured) {
    // A port written after the name is ignored: a Host is matched by its name.
    if (const auto authority = parseAuthority(name)) names.push_back(authority->host);
  }
  return names;
}

bool hostAllowed(const Authority& host, const std::vector<std::string>& allowed) {
  if (host.ip_literal) return true;  // DNS rebinding needs a name; an address cannot be rebound
  // *.localhost resolves to loopback inside the browser itself (RFC 6761), never through DNS.
  if (host.host.size() > 10 && host.host.ends_with(".localhost")) return true;
  return std::find(allowed.begin(), allowed.end(), host.host) != allowed.end();
}

int Origin::port() const {
  if (authority.port) return *authority.port;
  if (scheme == "http") return 80;
  if (scheme == "https") return 443;
  return 0;
}

std::optional<Origin> parseOrigin(std::string_view text) {
  text = trim(text);
  const auto separator = text.find("://");
  if (separator == std::string_view::npos || separator == 0) return std::nullopt;
  Origin origin;
  origin.scheme = lower(text.substr(0, separator));
  if (!std::all_of(origin.scheme.begin(), origin.scheme.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
      })) {
    return std::nullopt;
  }
  std::string_view rest = text.substr(separator + 3);
  if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);  // tolerated in configuration
  if (rest.find_first_of("/?#@") != std::string_view::npos) return std::nullopt;
  const auto authority = parseAuthority(rest);
  if (!authority) return std::nullopt;
  origin.authority = *authority;
  return origin;
}

std::string canonicalOrigin(const Origin& origin) {
  const bool v6 = origin.authority.host.find(':') != std::string::npos;
  return origin.scheme + "://" + (v6 ? "[" + origin.authority.host + "]" : origin.authority.host) + ":" +
         std::to_string(origin.port());
}

bool sameOrigin(const Origin& origin, const Authority& host) {
  if (origin.authority.host != host.host) return false;
  if (host.port) return origin.port() == *host.port;
  // A Host without a port: the client spoke to its scheme's default port.
  return !origin.authority.port || origin.port() == (origin.scheme == "https" ? 443 : 80);
}

bool isJsonContentType(std::string_view content_type) {
  const std::string_view media = trim(content_type.substr(0, content_type.find(';')));
  return lower(media) == "application/json";
}

std::optional<std::string> bearerToken(std::string_view authorization) {
  authorization = trim(authorization);
  const auto space = authorization.find(' ');
  if (space == std::string_view::npos || lower(authorization.substr(0, space)) != "bearer") return std::nullopt;
  const std::string_view token = trim(authorization.substr(space + 1));
  if (token.empty()) return std::nullopt;
  return std::string(token);
}

bool constantTimeEquals(std::string_view a, std::string_view b) {
  // Every byte of the longer one is looked at; the only thing the time shows is the length.
  const std::size_t n = std::max(a.size(), b.size());
  volatile unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    difference = static_cast<unsigned char>(difference | (x ^ y));
  }
  return difference == 0;
}

}  // namespace vergence::api::access
