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

// The band-passed part of `image` inside `r`, as floats; the blur reads the pixels around `r`
// where the image has them, so that the window's edges are not the image's.
cv::Mat bandPassed(const cv::Mat& image, const cv::Rect& r, const CentralCorrelationParams& p) {
  if (p.band_coarse_px <= 0) {
    cv::Mat raw;
    image(r).convertTo(raw, CV_32F);
    return raw;
  }
  const int margin = static_cast<int>(std::ceil(3 * p.band_coarse_px));
  const cv::Rect padded =
      cv::Rect(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin) &
      cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat source;
  image(padded).convertTo(source, CV_32F);
  cv::Mat fine, coarse;
  cv::GaussianBlur(source, fine, cv::Size(0, 0), std::max(0.3, p.band_fine_px));
  cv::GaussianBlur(source, coarse, cv::Size(0, 0), p.band_coarse_px);
  const cv::Mat band = fine - coarse;
  return band(r - padded.tl()).clone();
}

}  // namespace

double zncc(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.size() == b.size() && a.channels() == 1 && b.channels() == 1);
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
  cv::Scalar mean, deviation;
  cv::meanStdDev(left_gray(left_window), mean, deviation);
  if (deviation[0] < params.min_texture) return std::nullopt;
  const cv::Mat tmpl = bandPassed(left_gray, left_window, params);
  cv::meanStdDev(tmpl, mean, deviation);
  if (deviation[0] < 1e-3) return std::nullopt;  // shading and nothing else: no texture in band

  // The search, cut to the image; `zero` is the column of the unshifted window.
  const cv::Rect wanted(right_window.x - params.max_shift_px, right_window.y - params.vertical_px,
                        params.window_px + 2 * params.max_shift_px,
                        params.window_px + 2 * params.vertical_px);
  const cv::Rect search = wanted & cv::Rect(0, 0, right_gray.cols, right_gray.rows);
  cv::Mat response;
  cv::matchTemplate(bandPassed(right_gray, search, params), tmpl, response, cv::TM_CCOEFF_NORMED);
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
