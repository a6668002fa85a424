// The "publish now" rule (see status_change.hpp).
#include "vergence/mqtt/status_change.hpp"

namespace vergence::mqtt {
namespace {

using nlohmann::json;

json at(const json& document, const json::json_pointer& pointer) {
  return document.contains(pointer) ? document.at(pointer) : json(nullptr);
}

}  // namespace

bool notableChange(const json& before, const json& after) {
  if (before.is_null()) return true;
  for (const char* key : {"/mode", "/converged", "/health/state", "/target"}) {
    if (at(before, json::json_pointer(key)) != at(after, json::json_pointer(key))) return true;
  }
  for (const char* key : {"/depth_mm", "/faces/left", "/faces/right"}) {
    if (at(before, json::json_pointer(key)).is_null() !=
        at(after, json::json_pointer(key)).is_null())
      return true;
  }
  return false;
}

}  // namespace vergence::mqtt
