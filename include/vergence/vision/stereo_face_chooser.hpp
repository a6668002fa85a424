// Chooses one face per eye from the detector's candidates, consistently: the one that
// continues the track and agrees with the other eye (similar size and height), weighted by the
// detector's own confidence. Never simply the last box the detector returned.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "vergence/vision/face_detector.hpp"
#include "vergence/vision/face_tracker.hpp"

namespace vergence::vision {

struct ChooserWeights {
  double confidence = 1.0;   // per log(1 + neighbours)
  double track = 3.0;        // for landing on the prediction
  double stereo = 2.0;       // for agreeing with the other eye
  double track_gate_sigma = 4.0;  // beyond this a candidate does not continue the track
  double height_tolerance = 0.15;  // of the face size: |y_left - y_right| / size
  double size_tolerance = 0.2;     // |log(size ratio)|
};

// Index into each eye's candidates (left, right), nullopt where no face was chosen.
using StereoChoice = std::array<std::optional<std::size_t>, 2>;

// How well two boxes of the two eyes can be the same face: 1 identical height and size, 0 not.
double stereoAgreement(const cv::Rect& left, const cv::Rect& right, const ChooserWeights& weights);
// How well a box continues a track: 1 on the prediction, 0 beyond the gate.
double trackContinuation(const cv::Rect& box, const FacePrediction& prediction,
                         const ChooserWeights& weights);

StereoChoice chooseStereoFaces(const std::array<std::vector<Detection>, 2>& candidates,
                               const std::array<std::optional<FacePrediction>, 2>& predictions,
                               const ChooserWeights& weights = {});

}  // namespace vergence::vision
