// JSON for samples, the fitted head and the fit.
#include "vergence/calibration/calibration_json.hpp"

#include <stdexcept>

namespace vergence::calibration {

using nlohmann::json;

namespace {

json point(const cv::Vec3d& p) { return {{"x", p[0]}, {"y", p[1]}, {"z", p[2]}}; }
json pixel(const cv::Point2d& p) { return {{"x", p.x}, {"y", p.y}}; }

double number(const json& j, const char* key) {
  if (!j.contains(key) || !j.at(key).is_number()) {
    throw std::runtime_error(std::string(key) + " is missing or not a number");
  }
  return j.at(key).get<double>();
}

json camera(const CameraCalibration& c) {
  return {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"distortion", c.distortion}};
}

CameraCalibration cameraFromJson(const json& j) {
  CameraCalibration c{number(j, "fx"), number(j, "fy"), number(j, "cx"), number(j, "cy"), {}};
  if (j.contains("distortion")) c.distortion = j.at("distortion").get<std::vector<double>>();
  if (!(c.fx > 0 && c.fy > 0)) throw std::runtime_error("fx and fy must be positive");
  return c;
}

}  // namespace

json toJson(const CalibrationSample& s) {
  json targets = json::object();
  for (Joint joint : kAllJoints) targets[jointName(joint)] = s.targets[static_cast<int>(joint)];
  json j = {{"point_mm", point(s.point_mm)},
            {"targets_qus", targets},
            {"centres_px", {{"left", pixel(s.centres[0])}, {"right", pixel(s.centres[1])}}},
            {"spread_px", {{"left", s.spread_px[0]}, {"right", s.spread_px[1]}}},
            {"box_centres_px", {{"left", pixel(s.box_centres[0])}, {"right", pixel(s.box_centres[1])}}},
            {"box_spread_px", {{"left", s.box_spread_px[0]}, {"right", s.box_spread_px[1]}}},
            {"frames", s.frames},
            {"recorded_at", s.recorded_at},
            {"group", s.group},
            {"pan_step_deg", s.pan_step_deg}};
  if (s.straight_ahead) j["distance_mm"] = s.point_mm[2];
  return j;
}

CalibrationSample sampleFromJson(const json& j) {
  CalibrationSample s;
  const json& p = j.at("point_mm");
  s.point_mm = {number(p, "x"), number(p, "y"), number(p, "z")};
  s.straight_ahead = j.contains("distance_mm");
  for (Joint joint : kAllJoints) {
    s.targets[static_cast<int>(joint)] = j.at("targets_qus").at(jointName(joint)).get<int>();
  }
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    const json& c = j.at("centres_px").at(eye);
    s.centres[e] = {number(c, "x"), number(c, "y")};
    s.spread_px[e] = j.at("spread_px").at(eye).get<double>();
    const json& b = j.at("box_centres_px").at(eye);
    s.box_centres[e] = {number(b, "x"), number(b, "y")};
    s.box_spread_px[e] = j.at("box_spread_px").at(eye).get<double>();
  }
  s.frames = j.at("frames").get<int>();
  s.recorded_at = j.value("recorded_at", std::string());
  s.group = j.value("group", 0);
  s.pan_step_deg = j.value("pan_step_deg", 0.0);
  return s;
}

json toJson(const geometry::HeadCalibration& c) {
  json joints = json::object();
  for (Joint joint : kAllJoints) {
    const auto& k = c.joints[static_cast<int>(joint)];
    joints[jointName(joint)] = {{"offset_deg", k.offset_deg}, {"scale", k.scale}};
  }
  json cameras = json::object();
  json latency = json::object();
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    cameras[eye] = c.cameras[e] ? camera(*c.cameras[e]) : json(nullptr);
    latency[eye] = c.latency_s[e] ? json(*c.latency_s[e] * 1000.0) : json(nullptr);
  }
  json j = {{"joints", joints}, {"cameras", cameras}, {"latency_ms", latency},
            {"optical_centre_ahead_mm", c.optical_centre_ahead_mm ? json(*c.optical_centre_ahead_mm) : json(nullptr)}};
  if (c.vergence_covariance) j["vergence_covariance"] = *c.vergence_covariance;
  return j;
}

geometry::HeadCalibration headCalibrationFromJson(const json& j) {
  geometry::HeadCalibration c;
  for (Joint joint : kAllJoints) {
    const json& k = j.at("joints").at(jointName(joint));
    c.joints[static_cast<int>(joint)] = {number(k, "offset_deg"), number(k, "scale")};
    if (!(c.joints[static_cast<int>(joint)].scale > 0.1 && c.joints[static_cast<int>(joint)].scale < 10)) {
      throw std::runtime_error(std::string("joints.") + jointName(joint) + ".scale is not plausible");
    }
  }
  for (int e = 0; e < 2; ++e) {
    const char* eye = e == 0 ? "left" : "right";
    if (j.contains("cameras") && j.at("cameras").contains(eye) && !j.at("cameras").at(eye).is_null()) {
      c.cameras[e] = cameraFromJson(j.at("cameras").at(eye));
    }
    if (j.contains("latency_ms") && j.at("latency_ms").contains(eye) && j.at("latency_ms").at(eye).is_number()) {
      c.latency_s[e] = j.at("latency_ms").at(eye).get<double>() / 1000.0;
    }
  }
  if (j.contains("optical_centre_ahead_mm") && j.at("optical_centre_ahead_mm").is_number()) {
    c.optical_centre_ahead_mm = j.at("optical_centre_ahead_mm").get<double>();
  }
  if (j.contains("vergence_covariance")) {
    c.vergence_covariance = j.at("vergence_covariance").get<std::array<double, 16>>();
  }
  return c;
}

json toJson(const KnownDistanceFit& fit) {
  json parameters = json::object();
  for (const FittedParameter& p : fit.parameters) {
    parameters[p.name] = {{"value", p.value}, {"sigma", p.sigma}, {"nominal", p.nominal}, {"fitted", p.fitted}};
  }
  json residuals = json::array();
  for (std::size_t i = 0; i < fit.residual_mm.size(); ++i) {
    const cv::Vec4d& px = fit.residual_px[i];
    residuals.push_back({{"sample", i},
                         {"depth_mm", std::isfinite(fit.residual_mm[i]) ? json(fit.residual_mm[i]) : json(nullptr)},
                         {"px", {{"left", {{"x", px[0]}, {"y", px[1]}}}, {"right", {{"x", px[2]}, {"y", px[3]}}}}},
                         {"dropped", fit.dropped && *fit.dropped == i}});
  }
  return {{"parameters", parameters},
          {"residuals", residuals},
          {"rms_px", fit.rms_px},
          {"distances", fit.distances},
          {"dropped", fit.dropped ? json(*fit.dropped) : json(nullptr)}};
}

}  // namespace vergence::calibration
