// The process-wide log: a mutex around stderr, the secrets to scrub, a test sink.
#include "vergence/log/log.hpp"

#include <iostream>
#include <mutex>
#include <vector>

namespace vergence::log {
namespace {

struct State {
  std::mutex mutex;
  std::vector<std::string> secrets;
  std::function<void(std::string_view)> sink;
};

State& state() {
  static State instance;  // outlives every thread that logs (function-local static)
  return instance;
}

const char* levelName(Level level) {
  switch (level) {
    case Level::Info: return "info";
    case Level::Warning: return "warning";
    case Level::Error: return "error";
  }
  return "info";
}

std::string scrubLocked(std::string text, const std::vector<std::string>& secrets) {
  for (const std::string& secret : secrets) {
    for (auto at = text.find(secret); at != std::string::npos; at = text.find(secret, at)) {
      text.replace(at, secret.size(), "(secret)");
      at += 8;
    }
  }
  return text;
}

}  // namespace

void write(Level level, std::string_view subsystem, std::string_view message) {
  State& s = state();
  std::string line = "vergence: ";
  line += levelName(level);
  line += ": ";
  line += subsystem;
  line += ": ";
  line += message;
  std::lock_guard lock(s.mutex);
  line = scrubLocked(std::move(line), s.secrets);
  if (s.sink) {
    s.sink(line);
    return;
  }
  line += '\n';
  std::cerr << line << std::flush;
}

void addSecret(const std::string& secret) {
  if (secret.empty()) return;
  State& s = state();
  std::lock_guard lock(s.mutex);
  for (const std::string& known : s.secrets) {
    if (known == secret) return;
  }
  s.secrets.push_back(secret);
}

std::string scrub(std::string text) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  return scrubLocked(std::move(text), s.secrets);
}

void setSink(std::function<void(std::string_view)> sink) {
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.sink = std::move(sink);
}

}  // namespace vergence::log
