// Sub-pixel correspondence of a face between the eyes: the centre part of the left eye's face
// box correlated (normalised cross-correlation) around the right eye's box, with a parabola
// through the peak. It measures the residual disparity far below the detector's jitter.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace vergence::vision {

struct PatchMatchParams {
  double patch_fraction = 0.6;   // the centre of the box: less background, which has other depths
  int max_patch_px = 80;         // larger patches are matched at a reduced scale
  double search_fraction = 0.15; // search radius as a fraction of the face size
  int min_search_px = 6;
  double min_score = 0.6;        // weaker correlations are not a match
};

struct PatchMatch {
  cv::Point2d offset;   // right-eye position minus left-eye position of the same face point
  double score = 0;     // normalised correlation at the peak, -1..1
};

// `left_box` in the left grey image; `right_guess` where the same centre should be in the right
// grey image (the right box's centre). nullopt when the search leaves the image or the peak is
// weak or on the search border.
std::optional<PatchMatch> matchFacePatch(const cv::Mat& left_gray, const cv::Rect2d& left_box,
                                         const cv::Mat& right_gray, cv::Point2d right_guess,
                                         const PatchMatchParams& params = {});

// Vertex of the parabola through (-1, a), (0, b), (1, c): the sub-sample peak offset in [-0.5, 0.5].
double parabolicPeakOffset(double a, double b, double c);

}  // namespace vergence::vision
