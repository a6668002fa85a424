// Strict JSON object reading for the configuration (see json_reader.hpp).
#include "json_reader.hpp"

#include <sstream>

namespace vergence::config_detail {

// Values quoted in refusals may come from outside (a PATCH body): never throw on their bytes.
std::string show(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

namespace {

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace

JsonReader::JsonReader(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw ConfigError((path_.empty() ? std::string("configuration") : path_) +
                      ": expected an object, got " + show(object_));
  }
}

void JsonReader::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(pathOf(key) + ": " + reason);
}

const nlohmann::json& JsonReader::value(const std::string& key) {
  read_.insert(key);
  return object_.at(key);
}

void JsonReader::number(const std::string& key, double& out, double low, double high) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_number()) fail(key, show(v) + " is not a number");
  double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, show(v) + " is not finite");
  if (d < low || d > high) {
    fail(key, formatNumber(d) + " is outside " + formatNumber(low) + ".." + formatNumber(high));
  }
  out = d;
}

void JsonReader::integer(const std::string& key, int& out, long low, long high) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_number_integer()) fail(key, show(v) + " is not an integer");
  long n = v.get<long>();
  if (n < low || n > high) {
    fail(key, std::to_string(n) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  }
  out = static_cast<int>(n);
}

void JsonReader::integer64(const std::string& key, std::int64_t& out, long long low, long long high) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_number_integer()) fail(key, show(v) + " is not an integer");
  // Above 2^63 nlohmann keeps an unsigned; it is out of any range we allow.
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(high)) {
    fail(key, show(v) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  }
  const long long n = v.get<long long>();
  if (n < low || n > high) {
    fail(key, std::to_string(n) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  }
  out = n;
}

void JsonReader::unsignedInteger(const std::string& key, unsigned& out) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 0xFFFFFFFFll) {
    fail(key, show(v) + " is not an unsigned 32-bit integer");
  }
  out = v.get<unsigned>();
}

void JsonReader::boolean(const std::string& key, bool& out) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_boolean()) fail(key, show(v) + " is not true or false");
  out = v.get<bool>();
}

void JsonReader::optionalBoolean(const std::string& key, std::optional<bool>& out) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (v.is_null()) {
    out.reset();
    return;
  }
  if (!v.is_boolean()) fail(key, show(v) + " is not true, false or null");
  out = v.get<bool>();
}

void JsonReader::string(const std::string& key, std::string& out, bool allow_empty) {
  if (!has(key)) return;
  const auto& v = value(key);
  if (!v.is_string()) fail(key, show(v) + " is not a string");
  std::string s = v.get<std::string>();
  if (s.empty() && !allow_empty) fail(key, "must not be empty");
  out = s;
}

int JsonReader::choice(const std::string& key, const std::vector<std::string>& choices) {
  if (!has(key)) return -1;
  const auto& v = value(key);
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  if (!v.is_string()) fail(key, show(v) + " is not one of " + list);
  const std::string s = v.get<std::string>();
  for (size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == s) return static_cast<int>(i);
  }
  fail(key, "\"" + s + "\" is not one of " + list);
}

const nlohmann::json* JsonReader::object(const std::string& key) {
  if (!has(key)) return nullptr;
  const auto& v = value(key);
  if (!v.is_object()) fail(key, "expected an object, got " + show(v));
  return &v;
}

const nlohmann::json* JsonReader::array(const std::string& key) {
  if (!has(key)) return nullptr;
  const auto& v = value(key);
  if (!v.is_array()) fail(key, "expected an array, got " + show(v));
  return &v;
}

void JsonReader::finish() const {
  for (const auto& [key, unused] : object_.items()) {
    if (!read_.count(key)) {
      std::string known;
      (void)unused;
      throw ConfigError(pathOf(key) + ": unknown key");
    }
  }
}

}  // namespace vergence::config_detail
