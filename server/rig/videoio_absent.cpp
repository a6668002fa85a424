// A build without OpenCV's videoio (VERGENCE_WITH_VIDEOIO=OFF, the lean image): nothing links
// it, and a source that needs it is refused (at start already, by app::checkSources).
#include <stdexcept>

#include "vergence/rig/videoio_support.hpp"

namespace vergence::rig {

bool videoioBuilt() { return false; }

std::unique_ptr<CameraSource> makeVideoioCamera(const CameraRequest& request, const Clock&,
                                                BackoffPolicy) {
  throw std::runtime_error(videoioRefusal("camera", request.source, false)
                               .value_or("camera \"" + request.source +
                                         "\": this build has no videoio"));
}

}  // namespace vergence::rig
