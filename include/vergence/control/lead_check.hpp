// How much of a pursuit's aim ahead the face's own track bears out. Each aim extrapolates the
// filtered track by its velocity over a lead; once the track has been measured past the time
// aimed at, the face's displacement from the aim's starting point is known, and the least-squares
// gain that scales the extrapolation onto it says how far ahead it is worth aiming, per axis.
// With frames every 33 ms and a lead of two or three frames it is about one (the constant-velocity
// extrapolation holds); with frames 0.2 to 0.6 s apart and leads as long (a camera whose latency
// is learnt, measured only at rest) the velocity from such frames turns over within the lead on a
// figure-eight, and extrapolating it aimed further off than not aiming ahead at all.
#pragma once

#include <array>
#include <deque>

#include <opencv2/core.hpp>

namespace vergence::control {

class LeadCheck {
 public:
  // The gain is fitted over this many checked aims: a slope from ten points is within about a
  // third of its spread, and at 30 checks a second they span a third of a second.
  static constexpr int kWindow = 10;

  void reset();
  // An aim made from the track's position `from_mm` at `from_s`, extrapolated by `lead_mm` to
  // `to_s`.
  void aimed(double from_s, const cv::Vec3d& from_mm, double to_s, const cv::Vec3d& lead_mm);
  // The track was measured at `time_s` (the filter's position after the measurement): aims whose
  // time it has passed are checked against where the track was then (linear between the
  // measurements either side).
  void measured(double time_s, const cv::Vec3d& position_mm);

  // Per axis of the base frame, between 0 (the extrapolation did no better than holding) and 1
  // (it held); 0 while an axis has nothing checked yet: unchecked, the first aim of a pursuit on
  // a camera 150 ms late looked 0.4 s ahead along the onset's velocity and put the face 220 px
  // off, where holding (geometric mode's aim) is off by the lead's travel alone.
  cv::Vec3d gain() const;
  int checked() const { return static_cast<int>(checks_.size()); }

 private:
  struct Aim {
    double from_s;
    cv::Vec3d from_mm;
    double to_s;
    cv::Vec3d lead_mm;
  };
  struct Point {
    double time_s;
    cv::Vec3d position_mm;
  };
  struct Check {
    cv::Vec3d predicted_mm;  // the lead aimed with
    cv::Vec3d actual_mm;     // how far the track went over it
  };
  std::deque<Aim> pending_;
  std::deque<Point> track_;
  std::deque<Check> checks_;
};

}  // namespace vergence::control
