// Profile matching for whole-view shifts.
#include "vergence/loop/view_shift.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vergence::loop {

namespace {

constexpr double kScale = 0.5;

std::vector<float> toVector(const cv::Mat& row) {
  cv::Mat flat = row.reshape(1, 1);
  return std::vector<float>(flat.begin<float>(), flat.end<float>());
}

// Normalised cross-correlation of a[i] with b[i + lag] over their overlap.
double correlation(const std::vector<float>& a, const std::vector<float>& b, int lag) {
  const int n = static_cast<int>(a.size());
  const int from = std::max(0, -lag), to = std::min(n, n - lag);
  if (to - from < n / 2) return -1;  // too little overlap to say
  double sa = 0, sb = 0;
  for (int i = from; i < to; ++i) {
    sa += a[i];
    sb += b[i + lag];
  }
  const double count = to - from;
  const double ma = sa / count, mb = sb / count;
  double ab = 0, aa = 0, bb = 0;
  for (int i = from; i < to; ++i) {
    const double da = a[i] - ma, db = b[i + lag] - mb;
    ab += da * db;
    aa += da * da;
    bb += db * db;
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : -1;
}

// The lag (profile samples, sub-sample) at which `after` best repeats `before`.
double bestLag(const std::vector<float>& before, const std::vector<float>& after, int max_lag) {
  if (before.size() != after.size() || before.size() < 8) return 0;
  max_lag = std::min(max_lag, static_cast<int>(before.size()) / 2);
  int best = 0;
  double best_score = -2;
  std::vector<double> scores(2 * max_lag + 1, -2);
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    const double s = correlation(before, after, lag);
    scores[lag + max_lag] = s;
    if (s > best_score) {
      best_score = s;
      best = lag;
    }
  }
  // A parabola through the peak and its neighbours places it between samples.
  if (best > -max_lag && best < max_lag) {
    const double l = scores[best - 1 + max_lag], c = scores[best + max_lag], r = scores[best + 1 + max_lag];
    const double denominator = l - 2 * c + r;
    if (denominator < 0) return best + std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5);
  }
  return best;
}

}  // namespace

ViewProfile viewProfile(const cv::Mat& image) {
  cv::Mat small, grey;
  cv::resize(image, small, cv::Size(), kScale, kScale, cv::INTER_AREA);
  if (small.channels() == 3) {
    cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = small;
  }
  cv::Mat across, down;
  cv::reduce(grey, across, 0, cv::REDUCE_AVG, CV_32F);
  cv::reduce(grey, down, 1, cv::REDUCE_AVG, CV_32F);
  return {toVector(across), toVector(down)};
}

cv::Point2d profileShift(const ViewProfile& before, const ViewProfile& after, double max_px) {
  const int max_lag = std::max(1, static_cast<int>(std::ceil(max_px * kScale)));
  return {bestLag(before.across, after.across, max_lag) / kScale,
          bestLag(before.down, after.down, max_lag) / kScale};
}

}  // namespace vergence::loop
