// Strict reading of one JSON object: every key read is ticked off, every key left over is an
// error, and every value is range-checked as it is read, naming its full path.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vergence/config/config_loader.hpp"

namespace vergence::config_detail {

// A value as JSON text for a refusal; invalid UTF-8 replaced, never thrown on.
std::string show(const nlohmann::json& value);

class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path);

  bool has(const std::string& key) const { return object_.contains(key); }
  std::string pathOf(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  void number(const std::string& key, double& out, double low, double high);
  void integer(const std::string& key, int& out, long low, long high);
  void integer64(const std::string& key, std::int64_t& out, long long low, long long high);
  void unsignedInteger(const std::string& key, unsigned& out);
  void boolean(const std::string& key, bool& out);
  // true, false, or null / absent for "not set" (configToJson echoes an unset one as null).
  void optionalBoolean(const std::string& key, std::optional<bool>& out);
  void string(const std::string& key, std::string& out, bool allow_empty = false);
  // A string that must be one of `choices`; returns its index, or -1 when the key is absent.
  int choice(const std::string& key, const std::vector<std::string>& choices);
  // A nested object: nullptr when the key is absent.
  const nlohmann::json* object(const std::string& key);
  const nlohmann::json* array(const std::string& key);
  // Any value, marked as read; the caller checks it.
  const nlohmann::json& raw(const std::string& key) { return value(key); }

  // Refuses every key that was not read.
  void finish() const;

 private:
  const nlohmann::json& value(const std::string& key);
  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace vergence::config_detail
