// The known-distance fit: a model of the head with a dozen parameters, pixel residuals, priors.
#include "vergence/calibration/known_distance_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "vergence/calibration/least_squares.hpp"
#include "vergence/geometry/triangulation.hpp"

namespace vergence::calibration {

namespace {

// The smallest spread a sample's mean face point is trusted to (px): sub-pixel matching of a
// face patch, averaged over a few frames, is good to about this.
constexpr double kMinSigmaPx = 0.05;
// The detector's box centre, averaged, is the face's centre to about this (px): it has a
// jitter of a pixel or two and its own small biases.
constexpr double kMinBoxSigmaPx = 0.3;
// How far from the face's centre the held face point may be (mm): wherever the face was
// first seen in its box, a few pixels from the centre.
constexpr double kFacePointPriorMm = 30.0;

enum Parameter {
  kLeftOffset, kLeftScale, kRightOffset, kRightScale, kTiltOffset, kTiltScale,
  kPanOffset, kPanScale, kVerticalSkew, kOpticalCentre, kParameterCount
};

struct Spec {
  const char* name;
  double prior_sigma;  // how far from nominal it may plausibly be
  double step;         // finite-difference step
};

constexpr Spec kSpecs[kParameterCount] = {
    {"left.offset_deg", 5.0, 1e-4},   {"left.scale", 0.2, 1e-6},
    {"right.offset_deg", 5.0, 1e-4},  {"right.scale", 0.2, 1e-6},
    {"tilt.offset_deg", 5.0, 1e-4},   {"tilt.scale", 0.2, 1e-6},
    {"pan.offset_deg", 2.0, 1e-4},    {"pan.scale", 0.2, 1e-6},
    {"eyes.vertical_skew_px", 30.0, 1e-3}, {"optical_centre_ahead_mm", 10.0, 1e-3},
};

// The head as a full parameter vector describes it.
struct HeadModel {
  std::array<geometry::JointCalibration, 4> joints{};
  double skew_px = 0;  // left eye's principal point this much lower, the right's higher
  double ahead_mm = 0;
};

class FitProblem {
 public:
  FitProblem(const control::ControlContext& nominal, const std::vector<CalibrationSample>& samples,
             std::array<bool, kParameterCount> free)
      : nominal_(nominal), samples_(samples), free_(free) {
    full_ = nominalValues();
    for (int k = 0; k < kParameterCount; ++k) {
      if (free_[k]) index_.push_back(k);
    }
    // One face point offset per group of samples (a fixation and its pan steps).
    for (const CalibrationSample& s : samples_) {
      if (!group_of_.count(s.group)) {
        const int next = static_cast<int>(group_of_.size());
        group_of_[s.group] = next;
      }
    }
  }
  std::size_t groupIndex(const CalibrationSample& s) const {
    return static_cast<std::size_t>(group_of_.at(s.group));
  }

  std::vector<double> nominalValues() const {
    std::vector<double> v(kParameterCount, 0.0);
    v[kLeftScale] = v[kRightScale] = v[kTiltScale] = v[kPanScale] = 1.0;
    v[kOpticalCentre] = nominal_.head.opticalCentreAheadMm();
    return v;
  }
  // The parameter vector: the free head parameters, then each sample's face point offset
  // (right, down from the face's centre, mm): nuisances the refined points need.
  std::vector<double> start() const {
    std::vector<double> x;
    for (int k : index_) x.push_back(full_[k]);
    x.resize(index_.size() + 2 * group_of_.size(), 0.0);
    return x;
  }
  std::vector<double> steps() const {
    std::vector<double> s;
    for (int k : index_) s.push_back(kSpecs[k].step);
    s.resize(index_.size() + 2 * group_of_.size(), 1e-3);
    return s;
  }
  const std::vector<int>& index() const { return index_; }

  std::vector<double> expand(const std::vector<double>& x) const {
    std::vector<double> v = full_;
    for (std::size_t i = 0; i < index_.size(); ++i) v[index_[i]] = x[i];
    return v;
  }
  std::vector<double> nuisance(const std::vector<double>& x) const {
    return {x.begin() + static_cast<long>(index_.size()), x.end()};
  }

  static HeadModel model(const std::vector<double>& v) {
    HeadModel m;
    m.joints[static_cast<int>(Joint::Left)] = {v[kLeftOffset], v[kLeftScale]};
    m.joints[static_cast<int>(Joint::Right)] = {v[kRightOffset], v[kRightScale]};
    m.joints[static_cast<int>(Joint::Tilt)] = {v[kTiltOffset], v[kTiltScale]};
    m.joints[static_cast<int>(Joint::Pan)] = {v[kPanOffset], v[kPanScale]};
    m.skew_px = v[kVerticalSkew];
    m.ahead_mm = v[kOpticalCentre];
    return m;
  }

  // The nominal context with the model applied: what the loop will use.
  control::ControlContext context(const HeadModel& m) const {
    control::ControlContext c = nominal_;
    c.joints = m.joints;
    c.head = geometry::HeadKinematics(nominal_.head.baselineMm(), m.ahead_mm);
    for (int e = 0; e < 2; ++e) c.cameras[e] = shifted(nominal_.cameras[e], e == 0 ? m.skew_px : -m.skew_px);
    return c;
  }

  static geometry::CameraModel shifted(const geometry::CameraModel& camera, double dy) {
    CameraCalibration k{camera.fx(), camera.fy(), camera.cx(), camera.cy() + dy, camera.distortion()};
    return geometry::CameraModel::fromCalibration(camera.width(), camera.height(), k);
  }

  static CameraCalibration calibrationOf(const geometry::CameraModel& camera) {
    return {camera.fx(), camera.fy(), camera.cx(), camera.cy(), camera.distortion()};
  }

  // The held face point of a sample: the known place moved by its offsets across the line
  // of sight (right, down).
  static cv::Vec3d facePoint(const CalibrationSample& s, double right_mm, double down_mm) {
    const cv::Vec3d& p = s.point_mm;
    cv::Vec3d right(p[2], 0, -p[0]);
    right /= std::max(1e-9, cv::norm(right));
    return p + right_mm * right + cv::Vec3d(0, down_mm, 0);
  }

  // Per sample and eye: the held point's x, y, then the box centre's x, y, in sigmas.
  void measurementResiduals(const HeadModel& m, const std::vector<double>& offsets,
                            const std::vector<std::size_t>& use, std::vector<double>& r) const {
    const control::ControlContext c = context(m);
    for (std::size_t s : use) {
      const CalibrationSample& sample = samples_[s];
      const geometry::HeadAngles angles = c.anglesOf(sample.targets);
      const std::size_t g = groupIndex(sample);
      const cv::Vec3d face_point = facePoint(sample, offsets[2 * g], offsets[2 * g + 1]);
      const double frames = std::sqrt(std::max(1, sample.frames));
      for (int e = 0; e < 2; ++e) {
        const auto eye = static_cast<geometry::Eye>(e);
        const geometry::Pose pose = c.head.eyePose(angles, eye);
        const auto held = c.camera(eye).project(pose.toLocal(face_point));
        const auto centre = c.camera(eye).project(pose.toLocal(sample.point_mm));
        if (!held || !centre) {
          r.insert(r.end(), {1e3, 1e3, 1e3, 1e3});
          continue;
        }
        const double sigma = std::max(kMinSigmaPx, sample.spread_px[e] / frames);
        const double box_sigma = std::max(kMinBoxSigmaPx, sample.box_spread_px[e] / frames);
        r.push_back((sample.centres[e].x - held->x) / sigma);
        r.push_back((sample.centres[e].y - held->y) / sigma);
        r.push_back((sample.box_centres[e].x - centre->x) / box_sigma);
        r.push_back((sample.box_centres[e].y - centre->y) / box_sigma);
      }
    }
  }

  ResidualFunction residuals(const std::vector<std::size_t>& use) const {
    return [this, use](const std::vector<double>& x, std::vector<double>& r) {
      r.clear();
      const std::vector<double> v = expand(x);
      const std::vector<double> offsets = nuisance(x);
      measurementResiduals(model(v), offsets, use, r);
      const std::vector<double> nominal = nominalValues();
      for (int k : index_) r.push_back((v[k] - nominal[k]) / kSpecs[k].prior_sigma);
      for (double o : offsets) r.push_back(o / kFacePointPriorMm);
    };
  }

 private:
  const control::ControlContext& nominal_;
  const std::vector<CalibrationSample>& samples_;
  std::array<bool, kParameterCount> free_;
  std::vector<double> full_;
  std::vector<int> index_;
  std::map<int, int> group_of_;  // sample group -> its face point offset's index
};

double span(const std::vector<CalibrationSample>& samples, const control::ControlContext& c, Joint j) {
  double low = 1e9, high = -1e9;
  for (const auto& s : samples) {
    const double a = geometry::positionToAngle(c.servos.joint(j), s.targets[static_cast<int>(j)]);
    low = std::min(low, a);
    high = std::max(high, a);
  }
  return samples.empty() ? 0 : high - low;
}

struct Solved {
  LeastSquaresResult result;
  std::vector<double> values;   // the head parameters, full vector
  std::vector<double> offsets;  // each sample's face point offset
  double measurement_chi2 = 0;
  int measurements = 0;
};

Solved solve(const FitProblem& problem, const std::vector<std::size_t>& use) {
  Solved s;
  s.result = solveLeastSquares(problem.residuals(use), problem.start(), problem.steps());
  s.values = problem.expand(s.result.x);
  s.offsets = problem.nuisance(s.result.x);
  std::vector<double> r;
  problem.measurementResiduals(FitProblem::model(s.values), s.offsets, use, r);
  for (double v : r) s.measurement_chi2 += v * v;
  s.measurements = static_cast<int>(r.size());
  return s;
}

// How far (px) a sample's horizontal disparity is from what a fitted head predicts for its
// known place: the vergence it shows against the one the head should have there.
double disparityMiss(const FitProblem& problem, const Solved& fitted, const CalibrationSample& s) {
  const control::ControlContext c = problem.context(FitProblem::model(fitted.values));
  const geometry::HeadAngles angles = c.anglesOf(s.targets);
  std::array<double, 2> predicted{};
  for (int e = 0; e < 2; ++e) {
    const auto eye = static_cast<geometry::Eye>(e);
    const auto p = c.camera(eye).project(c.head.eyePose(angles, eye).toLocal(s.point_mm));
    if (!p) return 1e3;
    predicted[e] = p->x;
  }
  return std::abs((s.centres[0].x - s.centres[1].x) - (predicted[0] - predicted[1]));
}

}  // namespace

int distinctDistances(const std::vector<CalibrationSample>& samples) {
  std::set<long> distances;
  for (const auto& s : samples) distances.insert(std::lround(cv::norm(s.point_mm)));
  return static_cast<int>(distances.size());
}

KnownDistanceFit fitKnownDistances(const control::ControlContext& given,
                                   const std::vector<CalibrationSample>& samples,
                                   const KnownDistanceOptions& options) {
  const int distances = distinctDistances(samples);
  if (distances < 2) {
    throw TooFewSamples("a fit needs samples at two or more distinct distances; there " +
                        std::string(distances == 1 ? "is one" : "are none") + " (" +
                        std::to_string(samples.size()) + " samples)");
  }
  control::ControlContext nominal = given;
  nominal.joints = {};

  std::array<bool, kParameterCount> free{};
  for (int k : {kLeftOffset, kLeftScale, kRightOffset, kRightScale, kTiltOffset, kVerticalSkew}) {
    free[k] = true;
  }
  free[kTiltScale] = span(samples, nominal, Joint::Tilt) >= options.min_span_deg;
  // The neck turned between samples (pan steps, off-axis places) tells its scale: the eyes
  // turn back by as much as it turns. Its offset stays nominal unless the face was placed off
  // the axis: a neck turned by p with the eyes turned back by p looks where a straight neck
  // does, and what tells them apart is only the eyes' parallax (under a tenth of p at 30 cm)
  // and the vergence's cos(p). Left free with pan steps alone it ran to 10 deg on seed-like
  // heads (truth 0.2) and read depth 5 % off through that cosine.
  free[kPanScale] = span(samples, nominal, Joint::Pan) >= options.min_span_deg;
  free[kPanOffset] = free[kPanScale] && std::any_of(samples.begin(), samples.end(), [](const auto& s) {
                       return std::abs(s.point_mm[0]) > 0.05 * std::abs(s.point_mm[2]);
                     });
  free[kOpticalCentre] = options.fit_optical_centre && distances >= 3;
  const FitProblem problem(nominal, samples, free);

  std::vector<std::size_t> use(samples.size());
  for (std::size_t i = 0; i < use.size(); ++i) use[i] = i;
  Solved solved = solve(problem, use);

  KnownDistanceFit fit;
  // From five samples on, one that disagrees with the rest by far is left out and the rest
  // refitted (a face that moved, a wrong distance typed in). Each sample is judged by how well
  // the others predict it (a fit with it would bend towards it and hide it).
  if (samples.size() >= 5) {
    std::vector<double> misses;  // px: the sample against the fit of the others
    for (std::size_t left_out : use) {
      std::vector<std::size_t> rest;
      for (std::size_t s : use) {
        if (s != left_out) rest.push_back(s);
      }
      const Solved others = solve(problem, rest);
      // Its disparity against the others' head (the held points; its own face point offset
      // free, since only the offset across both eyes is the sample's own).
      misses.push_back(disparityMiss(problem, others, samples[left_out]));
    }
    const std::size_t worst = static_cast<std::size_t>(std::max_element(misses.begin(), misses.end()) - misses.begin());
    std::vector<std::size_t> rest;
    std::vector<CalibrationSample> kept;
    for (std::size_t s : use) {
      if (s == worst) continue;
      rest.push_back(s);
      kept.push_back(samples[s]);
    }
    // It is an outlier when the others agree among themselves far better than with it.
    if (misses[worst] > 1.0 && distinctDistances(kept) >= 2) {
      const Solved others = solve(problem, rest);
      double sum = 0;
      for (std::size_t s : rest) sum += std::pow(disparityMiss(problem, others, samples[s]), 2);
      const double rest_rms = std::sqrt(sum / static_cast<double>(rest.size()));
      if (misses[worst] > 5.0 * std::max(rest_rms, 0.05)) {
        fit.dropped = worst;
        use = rest;
        solved = others;
      }
    }
  }

  const HeadModel model = FitProblem::model(solved.values);
  const control::ControlContext fitted = problem.context(model);
  fit.calibration.joints = model.joints;
  for (int e = 0; e < 2; ++e) fit.calibration.cameras[e] = FitProblem::calibrationOf(fitted.cameras[e]);
  if (free[kOpticalCentre]) fit.calibration.optical_centre_ahead_mm = model.ahead_mm;

  // Uncertainties: the covariance scaled by how well the model fits (never below its noise).
  const int dof = std::max(1, solved.measurements - static_cast<int>(problem.index().size()));
  const double scale = std::max(1.0, solved.measurement_chi2 / dof);
  const std::vector<double> nominal_values = problem.nominalValues();
  std::array<double, kParameterCount> sigma{};
  std::array<int, kParameterCount> position{};
  position.fill(-1);
  for (std::size_t i = 0; i < problem.index().size(); ++i) {
    const int k = problem.index()[i];
    position[k] = static_cast<int>(i);
    sigma[k] = std::sqrt(std::max(0.0, solved.result.covariance.at<double>(static_cast<int>(i), static_cast<int>(i)) * scale));
  }
  for (int k = 0; k < kParameterCount; ++k) {
    fit.parameters.push_back({kSpecs[k].name, solved.values[k], free[k] ? sigma[k] : 0.0,
                              nominal_values[k], free[k]});
  }
  // The vergence block (left offset, left scale, right offset, right scale) for the depth's
  // error bar: depth depends on the sum of the eyes' angles.
  std::array<double, 16> vergence{};
  const int block[4] = {kLeftOffset, kLeftScale, kRightOffset, kRightScale};
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      vergence[4 * a + b] =
          solved.result.covariance.at<double>(position[block[a]], position[block[b]]) * scale;
    }
  }
  fit.calibration.vergence_covariance = vergence;

  // Residuals per sample (also for a dropped one), in pixels and as depth error.
  double sum_sq = 0;
  int count = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const CalibrationSample& sample = samples[s];
    const geometry::HeadAngles angles = fitted.anglesOf(sample.targets);
    const std::size_t g = problem.groupIndex(sample);
    const cv::Vec3d face_point =
        FitProblem::facePoint(sample, solved.offsets[2 * g], solved.offsets[2 * g + 1]);
    cv::Vec4d px(0, 0, 0, 0);
    for (int e = 0; e < 2; ++e) {
      const auto eye = static_cast<geometry::Eye>(e);
      const auto p = fitted.camera(eye).project(fitted.head.eyePose(angles, eye).toLocal(face_point));
      if (p) {
        px[2 * e] = sample.centres[e].x - p->x;
        px[2 * e + 1] = sample.centres[e].y - p->y;
      }
    }
    fit.residual_px.push_back(px);
    if (!fit.dropped || *fit.dropped != s) {
      for (int k = 0; k < 4; ++k) sum_sq += px[k] * px[k];
      count += 4;
    }
    const auto hit = geometry::triangulateRays(
        fitted.head, angles, fitted.camera(geometry::Eye::Left).pixelToRay(sample.centres[0]),
        fitted.camera(geometry::Eye::Right).pixelToRay(sample.centres[1]));
    fit.residual_mm.push_back(hit ? hit->depth_mm - fitted.head.depthOf(angles, face_point)
                                  : std::nan(""));
  }
  fit.rms_px = count > 0 ? std::sqrt(sum_sq / count) : 0;
  fit.distances = distances;
  return fit;
}

}  // namespace vergence::calibration
