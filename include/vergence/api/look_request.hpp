// A "look" command's body, the same over HTTP (POST /api/look) and MQTT (<prefix>/look):
// {"point_mm": {x, y, z}} or {"eye": "left"|"right", "pixel": {x, y}, "depth_mm": D}.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <variant>

#include "vergence/geometry/head_kinematics.hpp"
#include "vergence/loop/control_loop.hpp"

namespace vergence::api {

struct LookRequest {
  std::optional<cv::Vec3d> point_mm;  // set: look at this point; else the pixel of `eye`
  geometry::Eye eye = geometry::Eye::Left;
  cv::Point2d pixel;
  std::optional<double> depth_mm;
};

// The request, or why not (a detail naming the key, for a 400 or a log line).
std::variant<LookRequest, std::string> parseLookRequest(const nlohmann::json& body);
loop::CommandResult applyLook(loop::ControlLoop& loop, const LookRequest& request);

}  // namespace vergence::api
