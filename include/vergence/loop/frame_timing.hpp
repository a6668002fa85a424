// Where the head was when a frame was exposed, and how sure that is. The frame's exposure
// estimate (a driver's or the simulator's stamp, or only its arrival) and its uncertainty are
// laid against the settle model's history of moves: a frame is at rest when no joint can have
// moved at any time it may have been exposed; otherwise it is placed on the joints' modelled
// positions, uncertain by half of what they travel within that time (plus the model's own
// jitter). Whatever the clock says, a frame whose timing is uncertain is never taken as still.
#pragma once

#include <array>

#include "vergence/control/settle_model.hpp"

namespace vergence::loop {

struct FrameMotion {
  double exposure_s = 0;       // best estimate, rig clock
  double uncertainty_s = 0;    // the exposure lies within this either side
  std::array<double, 4> position_qus{};  // modelled horn positions at the exposure, by Joint
  std::array<double, 4> sigma_qus{};     // one-sigma position uncertainty, by Joint
  std::array<double, 4> speed_qus_s{};   // modelled speed at the exposure, by Joint
  bool at_rest = false;        // no joint moved or settled at any time it may have been exposed
};

// The exposure of a stereo frame (the mean of both eyes' estimates) with an uncertainty that
// covers either eye's and their skew.
struct ExposureWindow {
  double exposure_s = 0;
  double uncertainty_s = 0;
};
ExposureWindow exposureOf(double left_s, double left_uncertainty_s, double right_s,
                          double right_uncertainty_s);

FrameMotion frameMotion(const control::SettleModel& settle, const ExposureWindow& exposure);

}  // namespace vergence::loop
