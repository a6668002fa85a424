// The pure parts of the access rules (CONTRACT.md "Access"): reading Host and Origin headers,
// deciding whether a Host names this server, whether an Origin is the server's own, whether a
// Content-Type is JSON, taking the Bearer token, and comparing tokens in constant time.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vergence::api::access {

// A Host header or an origin's authority, split: the host lower-cased without brackets or a
// trailing dot, the port when one was given.
struct Authority {
  std::string host;
  std::optional<int> port;
  bool ip_literal = false;  // IPv4 dotted quad or a bracketed IPv6 address
};

// nullopt when the text is not a host[:port] at all (bad characters, a port that is no number).
std::optional<Authority> parseAuthority(std::string_view text);

// The names a Host may carry besides IP literals: localhost, the machine's own name (as
// gethostname gives it, its first label, and that label with .local), and the configured ones.
std::vector<std::string> allowedHostNames(const std::string& machine_name, const std::vector<std::string>& configured);

// True when this Host header names this server (an IP literal, or a name in `allowed`).
bool hostAllowed(const Authority& host, const std::vector<std::string>& allowed);

struct Origin {
  std::string scheme;  // http | https | anything else
  Authority authority;
  int port() const;    // the explicit port, or the scheme's default (80, 443; 0 for others)
};

// "null" and anything that is not scheme://host[:port] give nullopt (a foreign origin).
std::optional<Origin> parseOrigin(std::string_view text);
// The origin in the canonical text form allowed_origins and cors_origins are compared in:
// scheme://host:port, lower case, the port always written.
std::string canonicalOrigin(const Origin& origin);

// True when the origin is the server the request was sent to: same host, and the same port
// (a Host without a port matches the origin scheme's default port).
bool sameOrigin(const Origin& origin, const Authority& host);

// application/json, in any case, with or without parameters (;charset=utf-8).
bool isJsonContentType(std::string_view content_type);

// The token of "Authorization: Bearer <token>" (scheme in any case); nullopt for another
// scheme or an empty token.
std::optional<std::string> bearerToken(std::string_view authorization);

// Compares without an early exit, so the time taken says nothing about where they differ.
bool constantTimeEquals(std::string_view a, std::string_view b);

}  // namespace vergence::api::access
