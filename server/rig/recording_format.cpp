// One frames.jsonl line to and from JSON (see recording_format.hpp).
#include "vergence/rig/recording_format.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace vergence::rig {

namespace {

using nlohmann::json;

constexpr std::array<const char*, 2> kEyes{"left", "right"};

json optionalNumber(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

json faceJson(const std::optional<RecordedFace>& face) {
  if (!face) return nullptr;
  return {{"x", face->box.x},        {"y", face->box.y},     {"w", face->box.width},
          {"h", face->box.height},   {"cx", face->centre.x}, {"cy", face->centre.y},
          {"tracked", face->tracked}};
}

const json& field(const json& object, const std::string& path, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) throw std::invalid_argument("no \"" + path + key + "\"");
  return *it;
}

double number(const json& object, const std::string& path, const char* key) {
  const json& v = field(object, path, key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw std::invalid_argument("\"" + path + key + "\" is not a finite number");
  }
  return v.get<double>();
}

std::uint64_t count(const json& object, const std::string& path, const char* key) {
  const json& v = field(object, path, key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) {
    throw std::invalid_argument("\"" + path + key + "\" is not a count (an integer >= 0)");
  }
  return v.get<std::uint64_t>();
}

const json& object(const json& parent, const std::string& path, const char* key) {
  const json& v = field(parent, path, key);
  if (!v.is_object()) throw std::invalid_argument("\"" + path + key + "\" is not an object");
  return v;
}

std::optional<double> optionalNumber(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::nullopt;
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    throw std::invalid_argument(std::string("\"") + key + "\" is not a number or null");
  }
  return it->get<double>();
}

std::optional<RecordedFace> faceFromJson(const json& faces, const char* eye) {
  const auto it = faces.find(eye);
  if (it == faces.end() || it->is_null()) return std::nullopt;
  const std::string path = std::string("faces.") + eye + ".";
  if (!it->is_object()) throw std::invalid_argument("\"" + path + "\" is not an object or null");
  RecordedFace face;
  face.box = {number(*it, path, "x"), number(*it, path, "y"), number(*it, path, "w"),
              number(*it, path, "h")};
  face.centre = {number(*it, path, "cx"), number(*it, path, "cy")};
  const auto tracked = it->find("tracked");
  face.tracked = tracked != it->end() && tracked->is_boolean() && tracked->get<bool>();
  return face;
}

TimestampSource timestampSourceNamed(const json& value, const std::string& path) {
  for (TimestampSource source : {TimestampSource::Simulated, TimestampSource::Driver,
                                 TimestampSource::PartHeader, TimestampSource::Arrival}) {
    if (value.is_string() && value.get<std::string>() == timestampSourceName(source)) return source;
  }
  throw std::invalid_argument("\"" + path + "timestamp_source\" is not one of simulated, driver, "
                              "part_header, arrival");
}

}  // namespace

const char* streamFile(int eye) {
  return eye == 0 ? kLeftStreamFile : kRightStreamFile;
}

json toJson(const RecordedFrame& f) {
  json eyes = json::object();
  for (int eye = 0; eye < 2; ++eye) {
    const RecordedImage& image = f.eyes[eye];
    eyes[kEyes[eye]] = {{"t_s", image.t_s},
                        {"offset", image.offset},
                        {"length", image.length},
                        {"sequence", image.sequence}};
    if (image.timestamp_source) {
      eyes[kEyes[eye]]["timestamp_source"] = timestampSourceName(*image.timestamp_source);
      eyes[kEyes[eye]]["timing_uncertainty_s"] = image.timing_uncertainty_s;
    }
  }
  json targets = json::object(), predicted = json::object();
  for (Joint joint : kAllJoints) {
    targets[jointName(joint)] = f.targets_qus[static_cast<int>(joint)];
    predicted[jointName(joint)] = f.predicted_deg[static_cast<int>(joint)];
  }
  return {{"frame", f.frame},
          {"left", eyes["left"]},
          {"right", eyes["right"]},
          {"mode", f.mode},
          {"processed", f.processed},
          {"converged", f.converged},
          {"targets_qus", targets},
          {"predicted_deg", predicted},
          {"faces", {{"left", faceJson(f.faces[0])}, {"right", faceJson(f.faces[1])}}},
          {"depth_mm", optionalNumber(f.depth_mm)},
          {"depth_sigma_mm", optionalNumber(f.depth_sigma_mm)}};
}

RecordedFrame recordedFrameFromJson(const json& line) {
  if (!line.is_object()) throw std::invalid_argument("the line is not a JSON object");
  RecordedFrame f;
  f.frame = count(line, "", "frame");
  for (int eye = 0; eye < 2; ++eye) {
    const json& image = object(line, "", kEyes[eye]);
    const std::string path = std::string(kEyes[eye]) + ".";
    f.eyes[eye].t_s = number(image, path, "t_s");
    f.eyes[eye].offset = count(image, path, "offset");
    f.eyes[eye].length = count(image, path, "length");
    const auto sequence = image.find("sequence");
    if (sequence != image.end()) f.eyes[eye].sequence = count(image, path, "sequence");
    const auto source = image.find("timestamp_source");
    if (source != image.end()) {
      f.eyes[eye].timestamp_source = timestampSourceNamed(*source, path);
      f.eyes[eye].timing_uncertainty_s = number(image, path, "timing_uncertainty_s");
    }
  }
  const json& mode = field(line, "", "mode");
  if (!mode.is_string()) throw std::invalid_argument("\"mode\" is not a string");
  f.mode = mode.get<std::string>();
  const auto flag = [&](const char* key) {
    const auto it = line.find(key);
    if (it == line.end()) return false;
    if (!it->is_boolean())
      throw std::invalid_argument(std::string("\"") + key + "\" is not true or false");
    return it->get<bool>();
  };
  f.processed = flag("processed");
  f.converged = flag("converged");
  const json& targets = object(line, "", "targets_qus");
  for (Joint joint : kAllJoints) {
    const std::uint64_t qus = count(targets, "targets_qus.", jointName(joint));
    if (qus > 16383)
      throw std::invalid_argument(std::string("\"targets_qus.") + jointName(joint) +
                                  "\" is above 16383");
    f.targets_qus[static_cast<int>(joint)] = static_cast<int>(qus);
  }
  if (line.contains("predicted_deg")) {
    const json& predicted = object(line, "", "predicted_deg");
    for (Joint joint : kAllJoints) {
      f.predicted_deg[static_cast<int>(joint)] =
          number(predicted, "predicted_deg.", jointName(joint));
    }
  }
  const json& faces = object(line, "", "faces");
  for (int eye = 0; eye < 2; ++eye) f.faces[eye] = faceFromJson(faces, kEyes[eye]);
  f.depth_mm = optionalNumber(line, "depth_mm");
  f.depth_sigma_mm = optionalNumber(line, "depth_sigma_mm");
  return f;
}

}  // namespace vergence::rig
