// Fuzz target: the query of a stream or snapshot URL (/stream/left.mjpg?quality=..&width=..,
// and mjpg-streamer's /?action=stream&eye=..), decoded as httplib decodes it. Contract: nothing
// throws; accepted options are within the ranges the JPEG encoder and the scaler are promised
// (quality 1..100, width 0 or 16..7680, fps 0 or 0.1..240); a refusal is a 400 JSON error that
// always dumps, whatever bytes the query decoded to (%c0%ae included).
#include <cmath>
#include <cstdint>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "fuzz_check.hpp"
#include "vergence/api/http_json.hpp"
#include "vergence/api/stream_request.hpp"
#include "vergence/hub/stream_options.hpp"

using vergence::hub::View;

namespace {

void checkRefusal(const httplib::Response& res) {
  FUZZ_CHECK(res.status == 400, "a refusal with status " + std::to_string(res.status));
  FUZZ_CHECK(vergence::fuzz::isValidJsonText(res.body), "a refusal that is not JSON: " + res.body);
}

void checkView(const httplib::Request& req, View view) {
  httplib::Response res;
  const auto request = vergence::api::parseStreamRequest(req, view, res);
  if (!request) {
    checkRefusal(res);
    return;
  }
  const auto& options = request->options;
  FUZZ_CHECK(options.view == view, "the view changed");
  FUZZ_CHECK(options.quality >= 1 && options.quality <= 100, "quality outside 1..100");
  FUZZ_CHECK(options.width == 0 || (options.width >= 16 && options.width <= 7680), "width outside 16..7680");
  FUZZ_CHECK(request->max_fps == 0 || (std::isfinite(request->max_fps) && request->max_fps >= 0.1 &&
                                       request->max_fps <= 240),
             "fps outside 0.1..240");
  FUZZ_CHECK(options.overlay == (req.get_param_value("overlay") == "1" || req.get_param_value("overlay") == "true"),
             "overlay is not what was asked");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  httplib::Request req;
  httplib::detail::parse_query_text(std::string(vergence::fuzz::asText(data, size)), req.params);
  // mjpg-streamer's form names the view in the query; an unknown one is refused as serveRoot does.
  if (req.has_param("eye")) {
    const std::string eye = req.get_param_value("eye");
    if (const auto view = vergence::hub::viewFromName(eye)) {
      FUZZ_CHECK(vergence::hub::viewName(*view) == eye, "a view name that does not round-trip");
    } else {
      httplib::Response res;
      vergence::api::sendError(res, 400, "bad value", "eye=" + eye + " is not one of left, right, stereo");
      checkRefusal(res);
    }
  }
  for (const View view : {View::Left, View::Right, View::Stereo}) checkView(req, view);
  return 0;
}
