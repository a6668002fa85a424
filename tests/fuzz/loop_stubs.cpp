// The two ControlLoop calls of look_request.cpp's applyLook, for the libFuzzer build only,
// which links the few server sources the targets call and not the loop. No target applies a
// look (they check parsing), so reaching one of these is itself a broken contract.
#include <cstdio>
#include <cstdlib>

#include "vergence/loop/control_loop.hpp"

namespace vergence::loop {

CommandResult ControlLoop::lookAt(const cv::Vec3d&) {
  std::fputs("fuzz: ControlLoop::lookAt reached; the fuzz build has no loop\n", stderr);
  std::abort();
}

CommandResult ControlLoop::lookAtPixel(geometry::Eye, cv::Point2d, std::optional<double>) {
  std::fputs("fuzz: ControlLoop::lookAtPixel reached; the fuzz build has no loop\n", stderr);
  std::abort();
}

}  // namespace vergence::loop
