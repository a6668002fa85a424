// ZNCC of the central windows, and its profile along the horizontal shift.
#include "vergence/vision/central_correlation.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "vergence/vision/subpixel_match.hpp"

namespace vergence::vision {

namespace {

cv::Rect squareAbout(cv::Point2d centre, int size) {
  return {static_cast<int>(std::lround(centre.x - size / 2.0)),
          static_cast<int>(std::lround(centre.y - size / 2.0)), size, size};
}

bool inside(const cv::Rect& r, const cv::Mat& image) {
  return (r & cv::Rect(0, 0, image.cols, image.rows)) == r;
}

}  // namespace

double zncc(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.type() == CV_8UC1 && b.type() == CV_8UC1);
  cv::Mat fa, fb;
  a.convertTo(fa, CV_64F);
  b.convertTo(fb, CV_64F);
  fa -= cv::mean(fa)[0];
  fb -= cv::mean(fb)[0];
  const double denominator = std::sqrt(fa.dot(fa) * fb.dot(fb));
  return denominator > 0 ? fa.dot(fb) / denominator : 0.0;
}

std::optional<CentralCorrelation> correlateCentres(const cv::Mat& left_gray,
                                                   cv::Point2d left_centre,
                                                   const cv::Mat& right_gray,
                                                   cv::Point2d right_centre,
                                                   const CentralCorrelationParams& params) {
  const cv::Rect left_window = squareAbout(left_centre, params.window_px);
  const cv::Rect right_window = squareAbout(right_centre, params.window_px);
  if (!inside(left_window, left_gray) || !inside(right_window, right_gray)) return std::nullopt;
  const cv::Mat tmpl = left_gray(left_window);
  cv::Scalar mean, deviation;
  cv::meanStdDev(tmpl, mean, deviation);
  if (deviation[0] < params.min_texture) return std::nullopt;

  // The search, cut to the image; `zero` is the column of the unshifted window.
  const cv::Rect wanted(right_window.x - params.max_shift_px, right_window.y - params.vertical_px,
                        params.window_px + 2 * params.max_shift_px,
                        params.window_px + 2 * params.vertical_px);
  const cv::Rect search = wanted & cv::Rect(0, 0, right_gray.cols, right_gray.rows);
  cv::Mat response;
  cv::matchTemplate(right_gray(search), tmpl, response, cv::TM_CCOEFF_NORMED);
  const int zero = right_window.x - search.x;
  // The profile along the shift: each column's best row.
  cv::Mat profile;
  cv::reduce(response, profile, 0, cv::REDUCE_MAX);
  const auto at = [&](int column) { return static_cast<double>(profile.at<float>(0, column)); };

  CentralCorrelation out;
  out.zncc = at(zero);
  int best = 0;
  for (int column = 1; column < profile.cols; ++column) {
    if (at(column) > at(best)) best = column;
  }
  out.peak = at(best);
  out.peak_inside = best > 0 && best < profile.cols - 1;
  double offset = 0;
  if (out.peak_inside) offset = parabolicPeakOffset(at(best - 1), at(best), at(best + 1));
  out.peak_shift_px = best - zero + offset;
  return out;
}

}  // namespace vergence::vision
