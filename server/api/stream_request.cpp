// Parsing and range checks of the stream query options.
#include "vergence/api/stream_request.hpp"

#include <cmath>
#include <cstdlib>

#include "vergence/api/http_json.hpp"

namespace vergence::api {
namespace {

std::optional<double> numberParam(const httplib::Request& req, const std::string& name, double low, double high,
                                  httplib::Response& res) {
  const std::string text = req.get_param_value(name.c_str());
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value < low || value > high) {
    sendError(res, 400, "bad value",
              name + "=" + text + " is not a number in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    return std::nullopt;
  }
  return value;
}

}  // namespace

std::optional<StreamRequest> parseStreamRequest(const httplib::Request& req, hub::View view,
                                                httplib::Response& res) {
  StreamRequest request;
  request.options.view = view;
  if (req.has_param("quality")) {
    const auto q = numberParam(req, "quality", 1, 100, res);
    if (!q) return std::nullopt;
    request.options.quality = static_cast<int>(std::lround(*q));
  }
  if (req.has_param("width")) {
    const auto w = numberParam(req, "width", 16, 7680, res);
    if (!w) return std::nullopt;
    request.options.width = static_cast<int>(std::lround(*w));
  }
  if (req.has_param("fps")) {
    const auto f = numberParam(req, "fps", 0.1, 240, res);
    if (!f) return std::nullopt;
    request.max_fps = *f;
  }
  if (req.has_param("overlay")) {
    const std::string o = req.get_param_value("overlay");
    if (o != "0" && o != "1" && o != "true" && o != "false") {
      sendError(res, 400, "bad value", "overlay=" + o + " is not one of 0, 1, true, false");
      return std::nullopt;
    }
    request.options.overlay = o == "1" || o == "true";
  }
  return request;
}

}  // namespace vergence::api
