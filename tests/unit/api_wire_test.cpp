// Pure parts of the API: route patterns, MJPEG part framing, stream query options, client cap.
#include <gtest/gtest.h>
#include <regex>

#include "vergence/api/client_limiter.hpp"
#include "vergence/api/mjpeg.hpp"
#include "vergence/api/router.hpp"
#include "vergence/api/stream_request.hpp"

namespace vergence::api {
namespace {

TEST(Router, PatternFromPathMatchesOneSegmentPerParameter) {
  const std::regex stream(Router::patternFromPath("/stream/{view}.mjpg"));
  std::smatch match;
  const std::string left = "/stream/left.mjpg";
  ASSERT_TRUE(std::regex_match(left, match, stream));
  EXPECT_EQ(match[1], "left");
  EXPECT_FALSE(std::regex_match(std::string("/stream/leftXmjpg"), stream));  // the dot is literal
  EXPECT_FALSE(std::regex_match(std::string("/stream/a/b.mjpg"), stream));
  EXPECT_TRUE(std::regex_match(std::string("/api/status"), std::regex(Router::patternFromPath("/api/status"))));
}

TEST(Mjpeg, PartHasBoundaryHeadersBodyAndCrlf) {
  std::string out;
  const std::vector<std::uint8_t> jpeg{0xFF, 0xD8, 0x01, 0xFF, 0xD9};
  mjpeg::appendPart(out, jpeg, 12.5);
  const std::string expected_head =
      "--vergenceframe\r\nContent-Type: image/jpeg\r\nContent-Length: 5\r\nX-Timestamp: 12.500000\r\n\r\n";
  ASSERT_EQ(out.substr(0, expected_head.size()), expected_head);
  EXPECT_EQ(out.substr(expected_head.size()), std::string("\xFF\xD8\x01\xFF\xD9\r\n", 7));
  EXPECT_EQ(mjpeg::contentType(), "multipart/x-mixed-replace;boundary=vergenceframe");
}

httplib::Request withParams(std::initializer_list<std::pair<const char*, const char*>> params) {
  httplib::Request req;
  for (const auto& [k, v] : params) req.params.emplace(k, v);
  return req;
}

TEST(StreamRequest, DefaultsAndValues) {
  httplib::Response res;
  auto parsed = parseStreamRequest(withParams({}), hub::View::Right, res);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->options.view, hub::View::Right);
  EXPECT_EQ(parsed->options.quality, 80);
  EXPECT_EQ(parsed->options.width, 0);
  EXPECT_FALSE(parsed->options.overlay);
  EXPECT_EQ(parsed->max_fps, 0);
  parsed = parseStreamRequest(withParams({{"quality", "55"}, {"width", "320"}, {"fps", "7.5"}, {"overlay", "true"}}),
                              hub::View::Stereo, res);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->options.quality, 55);
  EXPECT_EQ(parsed->options.width, 320);
  EXPECT_DOUBLE_EQ(parsed->max_fps, 7.5);
  EXPECT_TRUE(parsed->options.overlay);
}

TEST(StreamRequest, BadValuesAnswer400NamingTheOption) {
  for (const auto& [name, value] : {std::pair{"quality", "0"}, std::pair{"quality", "9x"}, std::pair{"width", "8"},
                                    std::pair{"fps", "-1"}, std::pair{"overlay", "yes"}}) {
    httplib::Response res;
    EXPECT_FALSE(parseStreamRequest(withParams({{name, value}}), hub::View::Left, res)) << name << "=" << value;
    EXPECT_EQ(res.status, 400);
    EXPECT_NE(res.body.find(name), std::string::npos) << res.body;
  }
}

TEST(ClientLimiter, RefusesAboveTheCapAndGivesPlacesBack) {
  ClientLimiter limiter(2);
  auto a = limiter.tryAcquire();
  auto b = limiter.tryAcquire();
  EXPECT_TRUE(a && b);
  EXPECT_FALSE(limiter.tryAcquire());
  EXPECT_EQ(limiter.active(), 2);
  EXPECT_EQ(limiter.refused(), 1u);
  a.reset();
  EXPECT_EQ(limiter.active(), 1);
  EXPECT_TRUE(limiter.tryAcquire());
  EXPECT_EQ(limiter.served(), 3u);
}

}  // namespace
}  // namespace vergence::api
