// Reading MJPEG streams as real servers frame them: mjpg-streamer's parts, parts without a
// Content-Length, boundaries declared with their dashes, bare LF, glued delimiters, bytes
// arriving one at a time; and the refusals: a part above the bound, headers without end.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vergence/rig/multipart_parser.hpp"

using namespace vergence::rig;

namespace {

std::string jpegLike(char fill, std::size_t n) {
  std::string s = "\xFF\xD8";
  s += std::string(n, fill);
  s += "\xFF\xD9";
  return s;
}

std::string bodyOf(const MultipartPart& part) { return {part.body.begin(), part.body.end()}; }

struct Collected {
  std::vector<MultipartPart> parts;
  bool ok = true;
  std::string error;
};

// Feeds `stream` in chunks of `chunk` bytes.
Collected parse(const std::string& boundary, const std::string& stream, std::size_t chunk,
                std::size_t max_part = 1 << 20) {
  MultipartParser parser(boundary, max_part);
  Collected c;
  for (std::size_t at = 0; at < stream.size() && c.ok; at += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - at);
    c.ok = parser.feed(stream.data() + at, n, [&](MultipartPart&& p) { c.parts.push_back(std::move(p)); });
  }
  c.error = parser.error();
  return c;
}

}  // namespace

TEST(MultipartParser, ReadsMjpgStreamersPartsWithTheirHeaders) {
  const std::string a = jpegLike('a', 300), b = jpegLike('b', 10);
  const std::string stream =
      "--boundarydonotcross\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(a.size()) +
      "\r\nX-Timestamp: 1765800000.123456\r\n\r\n" + a + "\r\n--boundarydonotcross\r\n"
      "Content-Type: image/jpeg\r\nContent-Length: " + std::to_string(b.size()) + "\r\nX-Timestamp: 1765800000.156789\r\n\r\n" + b +
      "\r\n--boundarydonotcross\r\n";
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, stream.size()}) {
    const Collected c = parse("boundarydonotcross", stream, chunk);
    ASSERT_TRUE(c.ok) << c.error;
    ASSERT_EQ(c.parts.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(bodyOf(c.parts[0]), a);
    EXPECT_EQ(bodyOf(c.parts[1]), b);
    EXPECT_EQ(c.parts[0].header("x-timestamp"), "1765800000.123456");
    EXPECT_EQ(c.parts[1].header("content-type"), "image/jpeg");
  }
}

TEST(MultipartParser, WithoutContentLengthThePartEndsAtTheNextBoundary) {
  const std::string a = jpegLike('x', 5000);
  const std::string stream = "--frame\r\nContent-Type: image/jpeg\r\n\r\n" + a + "\r\n--frame\r\n"
                             "Content-Type: image/jpeg\r\n\r\n" + a + "\r\n--frame--\r\n";
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{1000}}) {
    const Collected c = parse("frame", stream, chunk);
    ASSERT_TRUE(c.ok) << c.error;
    ASSERT_EQ(c.parts.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(bodyOf(c.parts[0]), a) << "the CRLF before the boundary is not part of the body";
    EXPECT_EQ(bodyOf(c.parts[1]), a);
  }
}

TEST(MultipartParser, ToleratesTheVariationsCamerasSend) {
  const std::string a = jpegLike('q', 100);
  // Declared with its dashes ("boundary=--myboundary") and sent as declared, LF line ends.
  Collected c = parse("--myboundary", "--myboundary\nContent-Type: image/jpeg\n\n" + a + "\n--myboundary\n", 5);
  ASSERT_TRUE(c.ok) << c.error;
  ASSERT_EQ(c.parts.size(), 1u);
  EXPECT_EQ(bodyOf(c.parts[0]), a);
  // Declared with dashes and sent with two more, as the RFC would have it.
  c = parse("--myboundary", "----myboundary\r\n\r\n" + a + "\r\n----myboundary\r\n", 4);
  ASSERT_EQ(c.parts.size(), 1u) << c.error;
  EXPECT_EQ(bodyOf(c.parts[0]), a);
  // The delimiter glued to the JPEG's end, with no line break; a blank line and a preamble.
  c = parse("ipcam", "preamble text\r\n--ipcam\r\nContent-Type: image/jpeg\r\n\r\n" + a + "--ipcam\r\n\r\n" + a + "\r\n\r\n--ipcam\r\n", 9);
  ASSERT_EQ(c.parts.size(), 2u) << c.error;
  EXPECT_EQ(bodyOf(c.parts[0]), a);
  EXPECT_EQ(bodyOf(c.parts[1]).substr(0, a.size()), a);
  // Header names in any case; a header line without a colon is ignored.
  c = parse("b", "--b\r\ncontent-LENGTH: 4\r\nweird line\r\n\r\nWXYZ\r\n--b\r\n", 2);
  ASSERT_EQ(c.parts.size(), 1u) << c.error;
  EXPECT_EQ(bodyOf(c.parts[0]), "WXYZ");
}

TEST(MultipartParser, APartAboveTheBoundIsRefusedWithoutReadingIt) {
  Collected c = parse("b", "--b\r\nContent-Length: 5000000\r\n\r\n" + std::string(1000, 'z'), 64, 100000);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.error, "part of 5000000 bytes is above the limit of 100000");
  EXPECT_TRUE(c.parts.empty());
  // Without a length, the bound is on what is held while looking for the boundary.
  c = parse("b", "--b\r\n\r\n" + std::string(300000, 'z'), 4096, 100000);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("without a boundary"), std::string::npos) << c.error;
  // Headers that never end.
  c = parse("b", "--b\r\n" + std::string(MultipartParser::kMaxHeaderBytes + 10, 'h'), 512);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("headers longer"), std::string::npos) << c.error;
  c = parse("b", "--b\r\nContent-Length: 12abc\r\n\r\n", 512);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.error, "part Content-Length \"12abc\" is not a number");
  // A stream that is not multipart at all.
  c = parse("b", std::string(200000, 'n'), 4096, 100000);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("no boundary"), std::string::npos) << c.error;
}

TEST(MultipartParser, TheBoundaryIsTakenFromTheContentType) {
  EXPECT_EQ(multipartBoundary("multipart/x-mixed-replace;boundary=boundarydonotcross"), "boundarydonotcross");
  EXPECT_EQ(multipartBoundary("multipart/x-mixed-replace; boundary=\"--frame\""), "--frame");
  EXPECT_EQ(multipartBoundary("Multipart/X-Mixed-Replace; Boundary=ABC; charset=x"), "ABC");
  EXPECT_EQ(multipartBoundary("image/jpeg"), std::nullopt);
  EXPECT_EQ(multipartBoundary("multipart/x-mixed-replace"), std::nullopt);
  EXPECT_EQ(multipartBoundary("multipart/x-mixed-replace;boundary="), std::nullopt);
}
