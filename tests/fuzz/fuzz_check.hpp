// What the fuzz targets share: a contract check that stops at once, under libFuzzer (which keeps
// the input as a crash file) and under the regression driver (which names the input) alike.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vergence::fuzz {

[[noreturn]] inline void contractBroken(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "%s:%d: contract broken: %s\n", file, line, what.c_str());
  std::abort();
}

// A document the server sends: it must parse back as JSON, which also proves it is valid UTF-8
// (nlohmann's parser refuses invalid sequences in strings).
inline bool isValidJsonText(const std::string& text) {
  return !nlohmann::json::parse(text, nullptr, false).is_discarded();
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace vergence::fuzz

#define FUZZ_CHECK(condition, what)                                         \
  do {                                                                      \
    if (!(condition)) ::vergence::fuzz::contractBroken(__FILE__, __LINE__, what); \
  } while (false)
