// Sub-pixel correspondence of a face between two images (the two eyes, or one eye's earlier
// frame and its current one): the centre part of a face box correlated (normalised
// cross-correlation) around a guess, with a parabola through the peak. It measures the
// residual disparity, and holds a face point steady, far below the detector's jitter.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace vergence::vision {

struct PatchMatchParams {
  double patch_fraction = 0.6;   // the centre of the box: less background, which has other depths
  // A near face is not flat in disparity: a frontal plane at depth Z seen by verged eyes has
  // a disparity that falls off with the square of the angle from the fixation, so a wide
  // patch averages it and reads the depth too far by about (half-width angle)^2 / 3. A patch
  // of at most 48 px (under 3.3 degrees either side at 640 px and 75 degrees) keeps that
  // below 0.1 %.
  int max_patch_px = 48;
  // The search radius: the guess is a detector box centre, which moves by up to a fifth of
  // the face size when the detector jumps between its scale steps.
  double search_fraction = 0.25;
  int min_search_px = 6;
  int max_search_px = 40;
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

// How alike two detections look: the centre parts of the two boxes, each resampled to the same
// small square, correlated (normalised, -1..1, the best of a few pixels' shift). It tells two
// eyes' detections of one face from two different faces that happen to stand at the same
// height and size, which the boxes alone cannot: in the simulated depth protocol one face's
// pairs measured 0.62-1.0 (0.90 and more where the face point's own match failed), the test's
// two different faces 0.34-0.40. nullopt when a box leaves its image.
std::optional<double> faceBoxLikeness(const cv::Mat& left_gray, const cv::Rect2d& left_box,
                                      const cv::Mat& right_gray, const cv::Rect2d& right_box,
                                      const PatchMatchParams& params = {});

}  // namespace vergence::vision
