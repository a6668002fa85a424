// JSON helpers shared by every route area.
#include "vergence/api/http_json.hpp"

#include <cmath>

namespace vergence::api {

std::string jsonText(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void sendJson(httplib::Response& res, const nlohmann::json& body, int status) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(jsonText(body), "application/json");
}

void sendError(httplib::Response& res, int status, const std::string& error, const std::string& detail) {
  sendJson(res, {{"error", error}, {"detail", detail}}, status);
}

std::optional<nlohmann::json> parseObjectBody(const httplib::Request& req, httplib::Response& res) {
  if (req.body.empty()) {
    sendError(res, 400, "bad body", "the request needs a JSON object body");
    return std::nullopt;
  }
  nlohmann::json body = nlohmann::json::parse(req.body, nullptr, false);
  if (body.is_discarded()) {
    sendError(res, 400, "bad body", "the body is not valid JSON");
    return std::nullopt;
  }
  if (!body.is_object()) {
    sendError(res, 400, "bad body", "the body must be a JSON object, got " + std::string(body.type_name()));
    return std::nullopt;
  }
  return body;
}

std::optional<double> requireNumber(const nlohmann::json& body, const std::string& key, httplib::Response& res) {
  const auto it = body.find(key);
  if (it == body.end()) {
    sendError(res, 400, "bad value", key + " is missing");
    return std::nullopt;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    sendError(res, 400, "bad value", key + ": " + jsonText(*it) + " is not a finite number");
    return std::nullopt;
  }
  return it->get<double>();
}

int httpStatusFor(loop::CommandResult::Code code) {
  switch (code) {
    case loop::CommandResult::Code::Ok: return 200;
    case loop::CommandResult::Code::BadRequest: return 400;
    case loop::CommandResult::Code::Conflict: return 409;
    case loop::CommandResult::Code::Unavailable: return 503;
  }
  return 500;
}

bool answerCommand(const loop::CommandResult& result, httplib::Response& res) {
  if (result.isOk()) return true;
  sendError(res, httpStatusFor(result.code), result.error, result.detail);
  return false;
}

}  // namespace vergence::api
