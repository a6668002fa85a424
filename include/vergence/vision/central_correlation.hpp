// How alike the two eyes' central windows are (zero-mean normalised cross-correlation, the
// seed's equation 2.1), and along which horizontal shift they would be most alike: the
// similarity the fuzzy vergence controller reads, and the side on which its match lies.
//
// The images are band-passed first (a difference of two Gaussian blurs). On raw grey levels
// the shading across a near face made windows 130 px apart correlate at 0.73, "high" for the
// rule base, and the eyes crept a twentieth of a degree a frame towards a match 17 degrees
// away; the band keeps the texture that moves with disparity and drops the shading that
// does not.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace vergence::vision {

// ZNCC of two single-channel windows of one size: 1 identical up to brightness and contrast,
// -1 inverted, about 0 unrelated; 0 when either has no texture at all.
double zncc(const cv::Mat& a, const cv::Mat& b);

struct CentralCorrelationParams {
  int window_px = 48;      // the square taken about each principal point
  int max_shift_px = 200;  // horizontal search either way (a face at 21 cm from parallel eyes)
  int vertical_px = 4;     // rows either way: a vertical offset between the eyes is beyond
                           // every vergence joint, and must not read as dissimilarity
  double min_texture = 2;  // grey levels of standard deviation below which a window is flat
  // The band: blurred by the first, minus blurred by the second (pixels); 0 for raw images.
  double band_fine_px = 1.0;
  double band_coarse_px = 4.0;
};

struct CentralCorrelation {
  double zncc = 0;  // at zero horizontal shift (best of the rows): the seed's input
  double peak = 0;  // the best ZNCC over all shifts
  // Where the left window's content lies in the right image, right minus left, sub-pixel.
  // Negative: the content is nearer than the point of gaze (the eyes must verge); positive:
  // farther (they must diverge).
  double peak_shift_px = 0;
  bool peak_inside = false;  // not on the search's border (which may be a slope, not a peak)
};

// `left_centre` and `right_centre` are the eyes' principal points. nullopt when the left
// window is flat or either window leaves its image; the search is cut to the image.
std::optional<CentralCorrelation> correlateCentres(const cv::Mat& left_gray,
                                                   cv::Point2d left_centre,
                                                   const cv::Mat& right_gray,
                                                   cv::Point2d right_centre,
                                                   const CentralCorrelationParams& params = {});

}  // namespace vergence::vision
