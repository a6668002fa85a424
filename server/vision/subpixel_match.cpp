// Sub-pixel stereo correspondence of a face patch by normalised cross-correlation.
#include "vergence/vision/subpixel_match.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vergence::vision {

double parabolicPeakOffset(double a, double b, double c) {
  const double denominator = a - 2 * b + c;
  if (denominator >= 0) return 0;  // not a maximum: no refinement
  return std::clamp(0.5 * (a - c) / denominator, -0.5, 0.5);
}

std::optional<PatchMatch> matchFacePatch(const cv::Mat& left_gray, const cv::Rect2d& left_box,
                                         const cv::Mat& right_gray, cv::Point2d right_guess,
                                         const PatchMatchParams& params) {
  const double size = 0.5 * (left_box.width + left_box.height);
  const int patch = std::clamp(static_cast<int>(std::lround(size * params.patch_fraction)), 8,
                               std::max(8, params.max_patch_px));
  const cv::Point2d left_centre(left_box.x + left_box.width / 2, left_box.y + left_box.height / 2);
  const cv::Rect tmpl_rect(static_cast<int>(std::lround(left_centre.x - patch / 2.0)),
                           static_cast<int>(std::lround(left_centre.y - patch / 2.0)), patch, patch);
  if ((tmpl_rect & cv::Rect(0, 0, left_gray.cols, left_gray.rows)) != tmpl_rect) return std::nullopt;
  const int radius = std::clamp(static_cast<int>(std::lround(size * params.search_fraction)),
                                params.min_search_px,
                                std::max(params.min_search_px, params.max_search_px));
  // Where the template's top-left would be if the guess were exact.
  const cv::Point2d guess_tl = right_guess - (left_centre - cv::Point2d(tmpl_rect.tl()));
  const cv::Rect search_rect(static_cast<int>(std::lround(guess_tl.x)) - radius,
                             static_cast<int>(std::lround(guess_tl.y)) - radius, patch + 2 * radius,
                             patch + 2 * radius);
  if ((search_rect & cv::Rect(0, 0, right_gray.cols, right_gray.rows)) != search_rect) {
    return std::nullopt;
  }
  const cv::Mat tmpl = left_gray(tmpl_rect), search = right_gray(search_rect);
  cv::Mat response;
  cv::matchTemplate(search, tmpl, response, cv::TM_CCOEFF_NORMED);
  double peak = 0;
  cv::Point at;
  cv::minMaxLoc(response, nullptr, &peak, nullptr, &at);
  if (peak < params.min_score) return std::nullopt;
  // A peak on the border may be the slope of one outside the search: not trusted.
  if (at.x <= 0 || at.y <= 0 || at.x >= response.cols - 1 || at.y >= response.rows - 1) {
    return std::nullopt;
  }
  const auto r = [&](int x, int y) { return static_cast<double>(response.at<float>(y, x)); };
  const double dx = parabolicPeakOffset(r(at.x - 1, at.y), r(at.x, at.y), r(at.x + 1, at.y));
  const double dy = parabolicPeakOffset(r(at.x, at.y - 1), r(at.x, at.y), r(at.x, at.y + 1));
  const cv::Point2d matched_tl =
      cv::Point2d(search_rect.tl()) + cv::Point2d(at.x + dx, at.y + dy);
  return PatchMatch{matched_tl - cv::Point2d(tmpl_rect.tl()), peak};
}

std::optional<double> faceBoxLikeness(const cv::Mat& left_gray, const cv::Rect2d& left_box,
                                      const cv::Mat& right_gray, const cv::Rect2d& right_box,
                                      const PatchMatchParams& params) {
  // Small enough that the eyes' different views of one face (a few degrees apart, a different
  // scale step of the detector) resample to the same picture, large enough to keep the eyes,
  // nose and mouth apart.
  constexpr int kSide = 24;
  std::array<cv::Mat, 2> patches;
  const std::array<const cv::Mat*, 2> images{&left_gray, &right_gray};
  const std::array<const cv::Rect2d*, 2> boxes{&left_box, &right_box};
  for (int eye = 0; eye < 2; ++eye) {
    const cv::Rect2d& box = *boxes[eye];
    const double w = box.width * params.patch_fraction, h = box.height * params.patch_fraction;
    const cv::Rect part(static_cast<int>(std::lround(box.x + (box.width - w) / 2)),
                        static_cast<int>(std::lround(box.y + (box.height - h) / 2)),
                        std::max(1, static_cast<int>(std::lround(w))),
                        std::max(1, static_cast<int>(std::lround(h))));
    const cv::Rect image(0, 0, images[eye]->cols, images[eye]->rows);
    if ((part & image) != part) return std::nullopt;
    cv::resize((*images[eye])(part), patches[eye], {kSide, kSide}, 0, 0, cv::INTER_AREA);
  }
  // The two boxes sit a few pixels differently on the face (the detector's scale steps and
  // jitter): the left's middle is looked for within a few resampled pixels of the right's.
  constexpr int kShift = 3;
  const cv::Mat middle = patches[0](cv::Rect(kShift, kShift, kSide - 2 * kShift, kSide - 2 * kShift));
  cv::Mat response;
  cv::matchTemplate(patches[1], middle, response, cv::TM_CCOEFF_NORMED);
  double peak = 0;
  cv::minMaxLoc(response, nullptr, &peak);
  return peak;
}

}  // namespace vergence::vision
