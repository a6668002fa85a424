// Parsing and applying a look command (see look_request.hpp).
#include "vergence/api/look_request.hpp"

#include <cmath>

#include "vergence/api/http_json.hpp"

namespace vergence::api {
namespace {

using nlohmann::json;

// A finite number at body[key], or the reason it is not one (naming `path`).
std::variant<double, std::string> finiteNumber(const json& body, const std::string& key,
                                               const std::string& path) {
  const auto it = body.find(key);
  if (it == body.end()) return path + " is missing";
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    return path + ": " + jsonText(*it) + " is not a finite number";
  return it->get<double>();
}

}  // namespace

std::variant<LookRequest, std::string> parseLookRequest(const json& body) {
  if (!body.is_object()) return std::string("the body must be a JSON object");
  LookRequest request;
  if (body.contains("point_mm")) {
    const json& value = body.at("point_mm");
    if (!value.is_object()) return std::string("point_mm must be an object {x, y, z}");
    cv::Vec3d point;
    for (int i = 0; i < 3; ++i) {
      const std::string axis(1, "xyz"[i]);
      const auto it = value.find(axis);
      if (it == value.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
        return "point_mm." + axis + " must be a finite number";
      }
      point[i] = it->get<double>();
    }
    request.point_mm = point;
    return request;
  }
  const auto eye = body.find("eye");
  if (eye == body.end() || !eye->is_string() || (*eye != "left" && *eye != "right")) {
    return std::string("give point_mm {x, y, z}, or eye (left | right) with pixel {x, y}");
  }
  request.eye = *eye == "left" ? geometry::Eye::Left : geometry::Eye::Right;
  const auto pixel = body.find("pixel");
  if (pixel == body.end() || !pixel->is_object())
    return std::string("pixel must be an object {x, y}");
  for (const char* axis : {"x", "y"}) {
    const auto value = finiteNumber(*pixel, axis, axis);
    if (const auto* error = std::get_if<std::string>(&value)) return *error;
    (axis[0] == 'x' ? request.pixel.x : request.pixel.y) = std::get<double>(value);
  }
  if (body.contains("depth_mm") && !body.at("depth_mm").is_null()) {
    const auto depth = finiteNumber(body, "depth_mm", "depth_mm");
    if (const auto* error = std::get_if<std::string>(&depth)) return *error;
    if (std::get<double>(depth) <= 0) return std::string("depth_mm must be positive");
    request.depth_mm = std::get<double>(depth);
  }
  return request;
}

loop::CommandResult applyLook(loop::ControlLoop& loop, const LookRequest& request) {
  if (request.point_mm) return loop.lookAt(*request.point_mm);
  return loop.lookAtPixel(request.eye, request.pixel, request.depth_mm);
}

}  // namespace vergence::api
