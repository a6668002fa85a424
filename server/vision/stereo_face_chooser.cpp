// The consistent choice of one face per eye among the detector's candidates.
#include "vergence/vision/stereo_face_chooser.hpp"

#include <cmath>

namespace vergence::vision {

namespace {

cv::Point2d centreOf(const cv::Rect& box) {
  return {box.x + box.width / 2.0, box.y + box.height / 2.0};
}

double sizeOf(const cv::Rect& box) { return 0.5 * (box.width + box.height); }

double candidateScore(const Detection& d, const std::optional<FacePrediction>& prediction,
                      const ChooserWeights& w) {
  double score = w.confidence * std::log1p(static_cast<double>(d.neighbours));
  if (prediction) score += w.track * trackContinuation(d.box, *prediction, w);
  return score;
}

}  // namespace

double stereoAgreement(const cv::Rect& left, const cv::Rect& right, const ChooserWeights& w) {
  const double size = 0.5 * (sizeOf(left) + sizeOf(right));
  const double dy = (centreOf(left).y - centreOf(right).y) / size / w.height_tolerance;
  const double ds = std::log(sizeOf(left) / sizeOf(right)) / w.size_tolerance;
  const double agreement = std::exp(-0.5 * (dy * dy + ds * ds));
  return agreement < std::exp(-0.5 * 9.0) ? 0.0 : agreement;  // beyond 3 tolerances: no
}

double trackContinuation(const cv::Rect& box, const FacePrediction& p, const ChooserWeights& w) {
  const cv::Point2d c = centreOf(box);
  // The box's own jitter (a few pixels, a tenth of its size) adds to the track's uncertainty.
  const double jitter = 2.0 + 0.05 * p.size;
  const double dx = (c.x - p.centre.x) / std::hypot(p.centre_sigma.x, jitter);
  const double dy = (c.y - p.centre.y) / std::hypot(p.centre_sigma.y, jitter);
  const double ds = (sizeOf(box) - p.size) / std::hypot(p.size_sigma, 2 * jitter);
  const double d2 = dx * dx + dy * dy + ds * ds;
  if (d2 > w.track_gate_sigma * w.track_gate_sigma) return 0.0;
  return std::exp(-0.5 * d2 / 4.0);
}

StereoChoice chooseStereoFaces(const std::array<std::vector<Detection>, 2>& candidates,
                               const std::array<std::optional<FacePrediction>, 2>& predictions,
                               const ChooserWeights& w) {
  StereoChoice best{};
  double best_score = 0;  // choosing nothing scores zero; any face scores more
  std::array<std::vector<double>, 2> scores;
  for (int eye = 0; eye < 2; ++eye) {
    for (const Detection& d : candidates[eye]) {
      scores[eye].push_back(candidateScore(d, predictions[eye], w));
    }
  }
  // Singles: a face in one eye only.
  for (int eye = 0; eye < 2; ++eye) {
    for (std::size_t i = 0; i < candidates[eye].size(); ++i) {
      if (scores[eye][i] > best_score) {
        best_score = scores[eye][i];
        best = {};
        best[eye] = i;
      }
    }
  }
  // Pairs: both scores plus their agreement; a pair that cannot be one face is not a pair.
  for (std::size_t l = 0; l < candidates[0].size(); ++l) {
    for (std::size_t r = 0; r < candidates[1].size(); ++r) {
      const double agreement = stereoAgreement(candidates[0][l].box, candidates[1][r].box, w);
      if (agreement <= 0) continue;
      const double score = scores[0][l] + scores[1][r] + w.stereo * agreement;
      if (score > best_score) {
        best_score = score;
        best = {l, r};
      }
    }
  }
  return best;
}

}  // namespace vergence::vision
