// Makes the image a stream serves from a stereo frame: one eye or both side by side, the
// overlay (face boxes, image centre cross, depth) drawn on, scaled to the asked width.
#pragma once

#include <opencv2/core.hpp>

#include "vergence/hub/stream_options.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::hub {

// Never writes into the frame's images (they are shared with the loop); empty when the
// asked eye has no image.
cv::Mat renderView(const rig::StereoFrame& frame, const loop::Annotations& annotations,
                   const StreamOptions& options);

// Draws one eye's overlay in place on `image` (a copy the caller owns).
void drawOverlay(cv::Mat& image, const loop::Annotations& annotations, int eye_index);

}  // namespace vergence::hub
