// JSON in and out of handlers: bodies parsed with the reason named, errors as the contract's
// {"error", "detail"}, a loop command's outcome mapped to its HTTP status.
#pragma once

#include <optional>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "vergence/loop/control_loop.hpp"

namespace vergence::api {

inline constexpr std::size_t kMaxBodyBytes = 64 * 1024;

// JSON text that is always valid UTF-8: strings from outside (paths, query values, device
// names, OS error texts) may hold any bytes, and a plain dump() throws on them. Invalid
// sequences become U+FFFD.
std::string jsonText(const nlohmann::json& value, int indent = -1);

void sendJson(httplib::Response& res, const nlohmann::json& body, int status = 200);
void sendError(httplib::Response& res, int status, const std::string& error, const std::string& detail);

// The request body as a JSON object, or nullopt after answering 400 (not JSON, not an object).
std::optional<nlohmann::json> parseObjectBody(const httplib::Request& req, httplib::Response& res);

// A finite number at `key`, or nullopt after answering 400 naming the key.
std::optional<double> requireNumber(const nlohmann::json& body, const std::string& key, httplib::Response& res);

// 200/400/409/503 from a loop command; false when it answered an error.
bool answerCommand(const loop::CommandResult& result, httplib::Response& res);
int httpStatusFor(loop::CommandResult::Code code);

}  // namespace vergence::api
