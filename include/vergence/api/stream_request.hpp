// The query options of a stream or snapshot URL, as ROS web_video_server users write them:
// quality, width (scaled), fps (cap), overlay. Bad values are refused with the option named.
#pragma once

#include <optional>
#include <string>

#include <httplib.h>

#include "vergence/hub/stream_options.hpp"

namespace vergence::api {

struct StreamRequest {
  hub::StreamOptions options;
  double max_fps = 0;  // 0: every frame
};

// Answers 400 naming the option and returns nullopt when one is bad.
std::optional<StreamRequest> parseStreamRequest(const httplib::Request& req, hub::View view,
                                                httplib::Response& res);

}  // namespace vergence::api
