// The MJPEG wire format: multipart/x-mixed-replace with a plain boundary token, a boundary
// line before every part (the first too), Content-Type, Content-Length and X-Timestamp per part.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vergence::api::mjpeg {

inline constexpr const char* kBoundary = "vergenceframe";

std::string contentType();  // multipart/x-mixed-replace;boundary=vergenceframe
// One whole part: boundary line, headers, blank line, the JPEG, CRLF.
void appendPart(std::string& out, const std::vector<std::uint8_t>& jpeg, double timestamp_s);

}  // namespace vergence::api::mjpeg
