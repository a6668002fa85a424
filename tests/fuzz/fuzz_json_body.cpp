// Fuzz target: a request body as the endpoints read it. The route handlers themselves need the
// whole running server (Services: the loop, the rig, OpenCV), so this feeds the pure functions
// every JSON endpoint calls: parseObjectBody (all of them), requireNumber on every key (jog,
// calibration, recordings, sim target), and parseLookRequest (POST /api/look and MQTT look).
// Contract: nothing throws; a refusal is a 400 whose body is a JSON error document that always
// dumps and parses back; an accepted look is finite (and its depth positive).
#include <cmath>
#include <cstdint>
#include <string>
#include <variant>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/look_request.hpp"

using nlohmann::json;
using vergence::fuzz::isValidJsonText;

namespace {

void checkErrorAnswer(const httplib::Response& res, int status) {
  FUZZ_CHECK(res.status == status, "a refusal with status " + std::to_string(res.status));
  FUZZ_CHECK(isValidJsonText(res.body), "an error body that is not JSON: " + res.body);
  const json document = json::parse(res.body);
  FUZZ_CHECK(document.is_object() && document.contains("error") && document.contains("detail"),
             "an error body without error and detail");
}

void checkNumbers(const json& body) {
  for (const auto& [key, value] : body.items()) {
    httplib::Response res;
    if (const auto number = vergence::api::requireNumber(body, key, res)) {
      FUZZ_CHECK(std::isfinite(*number), "requireNumber gave a number that is not finite");
    } else {
      checkErrorAnswer(res, 400);
    }
    if (value.is_object()) checkNumbers(value);  // nested ones: point_mm {x, y, z}, pixel {x, y}
  }
}

void checkLook(const json& body) {
  const auto look = vergence::api::parseLookRequest(body);
  if (const auto* reason = std::get_if<std::string>(&look)) {
    httplib::Response res;
    vergence::api::sendError(res, 400, "bad value", *reason);
    checkErrorAnswer(res, 400);
    return;
  }
  const auto& request = std::get<vergence::api::LookRequest>(look);
  if (request.point_mm) {
    for (int i = 0; i < 3; ++i) FUZZ_CHECK(std::isfinite((*request.point_mm)[i]), "a look point not finite");
    return;
  }
  FUZZ_CHECK(std::isfinite(request.pixel.x) && std::isfinite(request.pixel.y), "a look pixel not finite");
  FUZZ_CHECK(!request.depth_mm || (std::isfinite(*request.depth_mm) && *request.depth_mm > 0),
             "a look depth not finite and positive");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  httplib::Request req;
  req.body.assign(reinterpret_cast<const char*>(data), size);
  httplib::Response res;
  const auto body = vergence::api::parseObjectBody(req, res);
  if (!body) {
    checkErrorAnswer(res, 400);
    return 0;
  }
  FUZZ_CHECK(body->is_object(), "parseObjectBody accepted a body that is no object");
  checkNumbers(*body);
  checkLook(*body);
  // A body echoed back (as PATCH /api/config does) always dumps.
  FUZZ_CHECK(isValidJsonText(vergence::api::jsonText(*body)), "an accepted body does not dump back");
  return 0;
}
