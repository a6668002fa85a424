// Where the HTTP access token comes from (CONTRACT.md "Access"): VERGENCE_TOKEN overrides
// http.token and http.token_file (its first line); with http.generate_token a missing token file
// is made at first start (random, mode 0600), as Jupyter does. And the start-up refusal of a
// non-loopback bind without a token.
#pragma once

#include <string>

#include "vergence/config/config.hpp"

namespace vergence {

struct TokenOrigin {
  enum class Kind { None, Config, File, Generated, Environment };
  Kind kind = Kind::None;
  std::string file;  // for File and Generated
};

// Where http.token_file is: as given when absolute, else under state.dir (where what outlives
// the server lives; the container mounts its volume there).
std::string tokenFilePath(const Config& config);

// Fills http.token from the environment's value (null or empty: not set), http.token or
// http.token_file; makes the file when http.generate_token asks and `may_write` allows (false
// for --check-config, which writes nothing). Throws ConfigError naming the key, never the token.
TokenOrigin resolveAccessToken(Config& config, const char* environment_token, bool may_write);

// 127.0.0.0/8, ::1, ::ffff:127.x.x.x and "localhost".
bool isLoopbackBind(const std::string& bind);

// Throws ConfigError naming http.token when the bind reaches beyond this machine and no token
// is set (or about to be generated), unless the operator said --insecure-no-auth.
void requireTokenForNonLoopback(const HttpConfig& http, bool insecure_no_auth);

// A new random token: 48 hexadecimal digits (192 bits) from the kernel's generator.
std::string generateToken();

// What a token may hold: visible ASCII, no spaces (it travels in a header and a query).
bool isValidToken(const std::string& token);

}  // namespace vergence
