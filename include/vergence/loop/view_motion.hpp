// How the head's modelled moves turn each eye's view, and so shift what the eye sees: what a
// latency experiment waits to see (latency_learner.hpp) and what tells a moving frame's exposure
// within its window (exposure_resolver.hpp).
#pragma once

#include <opencv2/core.hpp>

#include "vergence/config/config.hpp"
#include "vergence/control/settle_model.hpp"

namespace vergence::loop {

// An eye's view direction (degrees) at a time, from the modelled horn positions: across, pan
// plus the eye's turn toward the right (the left eye's inward turn, the right eye's outward
// one); up and down, the tilt. `eye`: 0 left, 1 right.
cv::Point2d viewDirectionDeg(int eye, double time_s, const control::SettleModel& settle,
                             const ServosConfig& servos);

// Where a turn of the view by `deg` takes the image's content (pixels at focal length `fx`):
// turning right moves it left, looking up moves it down (image y points down).
cv::Point2d contentShiftPx(cv::Point2d deg, double fx);

// Where the content of a frame exposed at `from_s` is in one exposed at `to_s`, as far as the
// head's own moves take it.
cv::Point2d modelledViewShiftPx(int eye, double from_s, double to_s,
                                const control::SettleModel& settle, const ServosConfig& servos,
                                double fx);

}  // namespace vergence::loop
