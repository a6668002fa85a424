// GET / PATCH /api/config: the effective configuration, and the parameters that may change
// while running (baseline, FoV, control, detector), validated exactly like the file.
#include <nlohmann/json.hpp>

#include "vergence/api/http_json.hpp"
#include "vergence/api/openapi_doc.hpp"
#include "vergence/api/routes.hpp"
#include "vergence/config/config_loader.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

// Everything a PATCH may not touch: the document with the run-time keys taken out.
// A patched document may hold anything where an object was (`"rig": 5`): only objects are
// pruned, anything else stays and shows as a difference.
json fixedPart(json document) {
  if (!document.is_object()) return document;
  document.erase("control");
  document.erase("detector");
  for (const auto& [section, key] : {std::pair{"rig", "baseline_mm"}, std::pair{"cameras", "hfov_deg"}}) {
    if (const auto it = document.find(section); it != document.end() && it->is_object()) it->erase(key);
  }
  return document;
}

// The first JSON pointer where two documents differ, as a dotted key ("http.port").
std::string firstDifference(const json& before, const json& after) {
  const json patch = json::diff(before, after);
  if (patch.empty()) return {};
  std::string key = patch.front().at("path").get<std::string>().substr(1);
  for (char& c : key) {
    if (c == '/') c = '.';
  }
  return key;
}

// A merge patch's null removes a key (RFC 7396); a null where the configuration holds null
// already (an unknown camera latency, echoed as null) is the echo sent back, not a removal.
void dropUnchangedNulls(json& patch, const json& current) {
  if (!patch.is_object() || !current.is_object()) return;
  for (auto it = patch.begin(); it != patch.end();) {
    const auto there = current.find(it.key());
    if (it.value().is_null() && there != current.end() && there->is_null()) {
      it = patch.erase(it);
      continue;
    }
    if (there != current.end()) dropUnchangedNulls(it.value(), *there);
    ++it;
  }
}

// The stored configuration with the loop's live mode (PUT /api/mode changes it without a PATCH).
Config effectiveConfig(const Services& services) {
  Config config = services.config.get();
  config.control.mode = services.loop.status().mode;
  return config;
}

loop::RuntimeParameters runtimeParametersOf(const Config& config) {
  return {config.rig.baseline_mm, config.cameras.hfov_deg, config.control, config.detector};
}

void handlePatch(const httplib::Request& req, httplib::Response& res, Services& services) {
  const auto body = parseObjectBody(req, res);
  if (!body) return;
  std::lock_guard patching(services.config.patchMutex());
  const Config current = effectiveConfig(services);
  const json before = configToJson(current);
  json merged = before;
  json patch = *body;
  dropUnchangedNulls(patch, before);
  merged.merge_patch(patch);
  const auto refuseFixed = [&res](const std::string& key) {
    sendError(res, 400, "bad value",
              key + " cannot change at run time (only rig.baseline_mm, cameras.hfov_deg, control.*, detector.*)");
  };
  // Compared as written first: the echo hides the token as "(set)", so a patch of http.token
  // would otherwise parse to the same echo and pass unnoticed.
  if (const std::string key = firstDifference(fixedPart(before), fixedPart(merged)); !key.empty()) {
    refuseFixed(key);
    return;
  }
  // http is unchanged (just checked); it is parsed from the running configuration, not from
  // the echo, whose "(set)" is no token.
  merged.erase("http");
  Config next;
  try {
    next = configFromJson(merged);
  } catch (const ConfigError& e) {
    sendError(res, 400, "bad value", e.what());
    return;
  }
  next.http = current.http;
  const json after = configToJson(next);
  if (const std::string key = firstDifference(fixedPart(before), fixedPart(after)); !key.empty()) {
    refuseFixed(key);
    return;
  }
  if (!answerCommand(services.loop.setRuntimeParameters(runtimeParametersOf(next)), res)) return;
  if (next.control.mode != current.control.mode &&
      !answerCommand(services.loop.setMode(next.control.mode), res)) {
    return;
  }
  services.config.set(next);
  sendJson(res, after);
}

}  // namespace

void registerConfigRoutes(Router& router, Services& services) {
  router.add(Method::Get, "/api/config", doc::operation("The effective configuration, every key", "config"),
             [&](const httplib::Request&, httplib::Response& res) {
               sendJson(res, configToJson(effectiveConfig(services)));
             });
  json patch_op = doc::operation(
      "Change run-time parameters (JSON merge patch): rig.baseline_mm, cameras.hfov_deg, control.*, detector.*",
      "config");
  doc::withBody(patch_op, {{"type", "object"}});
  router.add(Method::Patch, "/api/config", patch_op,
             [&](const httplib::Request& req, httplib::Response& res) { handlePatch(req, res, services); });
}

}  // namespace vergence::api
