// A build with OpenCV's videoio (VERGENCE_WITH_VIDEOIO=ON): its sources go to OpenCvCamera.
#include "vergence/rig/opencv_camera.hpp"
#include "vergence/rig/videoio_support.hpp"

namespace vergence::rig {

bool videoioBuilt() { return true; }

std::unique_ptr<CameraSource> makeVideoioCamera(const CameraRequest& request, const Clock& clock,
                                                BackoffPolicy backoff) {
  return std::make_unique<OpenCvCamera>(request, clock, backoff);
}

}  // namespace vergence::rig
