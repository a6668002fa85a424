// Token resolution, generation and the loopback rule.
#include "vergence/config/access_token.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "vergence/config/config_loader.hpp"

namespace vergence {
namespace {

std::string trimmed(std::string line) {
  const auto begin = line.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return {};
  const auto end = line.find_last_not_of(" \t\r\n");
  return line.substr(begin, end - begin + 1);
}

std::string readFirstLine(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("http.token_file: " + path + " cannot be read (" + std::strerror(errno) + ")");
  std::string line;
  std::getline(in, line);
  line = trimmed(line);
  if (line.empty()) throw ConfigError("http.token_file: the first line of " + path + " is empty");
  if (!isValidToken(line)) {
    throw ConfigError("http.token_file: the first line of " + path +
                      " is not a token (visible ASCII characters only, no spaces)");
  }
  return line;
}

// O_EXCL: two servers starting at once never both write; the loser reads the winner's file.
bool writeNewTokenFile(const std::string& path, const std::string& token) {
  const std::filesystem::path file(path);
  std::error_code ignored;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ignored);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw ConfigError("http.token_file: cannot create " + path + " (" + std::strerror(errno) + ")");
  }
  const std::string text = token + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed) {
    ::unlink(path.c_str());
    throw ConfigError("http.token_file: cannot write " + path);
  }
  return true;
}

}  // namespace

bool isValidToken(const std::string& token) {
  if (token.empty()) return false;
  for (const char c : token) {
    if (c <= 0x20 || c >= 0x7F) return false;
  }
  return true;
}

std::string generateToken() {
  unsigned char bytes[24];
  std::size_t filled = 0;
  while (filled < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + filled, sizeof bytes - filled, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ConfigError(std::string("http.generate_token: no random bytes from the kernel (") + std::strerror(errno) + ")");
    }
    filled += static_cast<std::size_t>(n);
  }
  static const char* digits = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token += digits[b >> 4];
    token += digits[b & 15];
  }
  return token;
}

std::string tokenFilePath(const Config& config) {
  const std::filesystem::path file(config.http.token_file);
  if (file.empty() || file.is_absolute()) return file.string();
  return (std::filesystem::path(config.state.dir) / file).string();
}

TokenOrigin resolveAccessToken(Config& config, const char* environment_token, bool may_write) {
  HttpConfig& http = config.http;
  if (environment_token != nullptr && *environment_token != '\0') {
    const std::string token = trimmed(environment_token);
    if (!isValidToken(token)) {
      throw ConfigError("VERGENCE_TOKEN: not a token (visible ASCII characters only, no spaces)");
    }
    http.token = token;
    return {TokenOrigin::Kind::Environment, {}};
  }
  if (!http.token.empty()) return {TokenOrigin::Kind::Config, {}};
  if (http.token_file.empty()) return {};
  const std::string path = tokenFilePath(config);
  if (std::filesystem::exists(path)) {
    http.token = readFirstLine(path);
    return {TokenOrigin::Kind::File, path};
  }
  if (!http.generate_token) {
    throw ConfigError("http.token_file: " + path + " does not exist (set http.generate_token to have it made at first start)");
  }
  if (!may_write) return {TokenOrigin::Kind::Generated, path};
  const std::string token = generateToken();
  if (!writeNewTokenFile(path, token)) {
    http.token = readFirstLine(path);  // made by another start in the meantime
    return {TokenOrigin::Kind::File, path};
  }
  http.token = token;
  return {TokenOrigin::Kind::Generated, path};
}

bool isLoopbackBind(const std::string& bind) {
  if (bind == "localhost") return true;
  std::string address = bind;
  if (address.size() > 2 && address.front() == '[' && address.back() == ']') address = address.substr(1, address.size() - 2);
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

void requireTokenForNonLoopback(const HttpConfig& http, bool insecure_no_auth) {
  if (insecure_no_auth || isLoopbackBind(http.bind)) return;
  const bool token_coming = !http.token.empty() || (!http.token_file.empty() && http.generate_token);
  if (token_coming) return;
  throw ConfigError("http.token: http.bind \"" + http.bind +
                    "\" is reachable from other machines, and without a token anyone there can move the head; "
                    "set http.token, http.token_file or VERGENCE_TOKEN, or start with --insecure-no-auth");
}

}  // namespace vergence
