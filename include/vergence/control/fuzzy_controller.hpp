// Fuzzy vergence (Kyriakoulis and Gasteratos, reviewed in the seed's section 2.2.4): the eyes'
// vergence comes from a fuzzy system whose inputs are the ZNCC of the two eyes' central windows
// and the depth of the point of gaze (equation 2.2), through table 2.1 (fuzzy_vergence_rules).
// No face is needed for it: the eyes verge on whatever lies at the image centre.
//
// The neck does what it does in the other modes: when either eye sees a face, pan and tilt turn
// the head onto it (the version, Hering's conjugate part; the seed's head follows a face), and
// the eyes keep only the vergence. With no face in view the neck holds still and the eyes verge
// on the centre, as the published controller does; nothing sweeps the room.
//
// One addition to the published controller: its rule base takes the direction of a step from
// the depth of the gaze alone (diverge when near, verge when far), which drives the gaze to the
// boundary of "average" and "far" and never onto a face at 30 cm. ZNCC at zero shift cannot
// tell the sign; the same correlation along the horizontal shift can: the step goes towards
// the side where the windows match, by the size the fuzzy system gives (its rules taken by
// size: fuzzy_vergence_rules.hpp), never past that match. When the profile has no clear peak,
// the rule base's own direction stands.
#pragma once

#include <optional>
#include <string>

#include "vergence/control/controller.hpp"
#include "vergence/vision/central_correlation.hpp"

namespace vergence::control {

struct FuzzyVergence {
  double step_deg = 0;       // change of the total vergence (left + right), positive verging
  double fuzzy_deg = 0;      // the fuzzy system's output: signed ("rules"), else its size
  double gaze_depth_mm = 0;  // its depth input
  std::optional<vision::CentralCorrelation> correlation;  // its ZNCC input, and the profile
  std::string direction;  // "match", "rules" (no clear peak), "hold" or "flat"
};

class FuzzyController final : public Controller {
 public:
  // A match within this of zero shift is vergence done (a quarter pixel per eye).
  static constexpr double kHoldShiftPx = 0.5;
  // A profile peak below this (or on the search's border) says nothing about the side.
  static constexpr double kMinPeak = 0.5;
  // The gaze depth fed to the rules when the eyes are parallel or diverge (no point of gaze).
  static constexpr double kFarthestMm = 10000;
  // The central window: 0.6 of a face's box when one is seen (its inner part, less of the
  // background at another depth), within these bounds; without a face the largest.
  static constexpr int kMinWindowPx = 24, kMaxWindowPx = 48;

  explicit FuzzyController(const ControlContext& context);
  std::string name() const override { return "fuzzy"; }
  bool wantsImages() const override { return true; }
  // Without images there is nothing to verge on: the version alone.
  std::optional<ControlCommand> update(const vision::StereoFaces& faces,
                                       const HeadState& head) override;
  std::optional<ControlCommand> updateWithImages(const vision::StereoFaces& faces,
                                                 const HeadState& head,
                                                 const EyeImages& images) override;
  void reset() override {}
  void setContext(const ControlContext& context) override { context_ = context; }

  // Pure, for tests: the vergence step for these images at this head, and the whole command.
  FuzzyVergence vergence(const EyeImages& images, const vision::StereoFaces& faces,
                         const HeadState& head) const;
  std::optional<ControlCommand> step(const vision::StereoFaces& faces, const HeadState& head,
                                     const EyeImages* images) const;

 private:
  int windowPx(const vision::StereoFaces& faces) const;

  ControlContext context_;
};

}  // namespace vergence::control
