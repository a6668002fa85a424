// Loads the JSON configuration into typed structs, strictly (see config_loader.hpp).
#include "vergence/config/config_loader.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "vergence/config/access_token.hpp"
#include "mqtt_config.hpp"

namespace vergence {

using config_detail::JsonReader;
using nlohmann::json;

namespace {

constexpr double kHuge = std::numeric_limits<double>::max();

const std::vector<std::string> kModels{"micro_maestro_6", "mini_maestro_12", "mini_maestro_18",
                                       "mini_maestro_24"};
const std::vector<std::string> kProtocols{"compact", "pololu"};
const std::vector<std::string> kOnExit{"off", "neutral", "hold"};
const std::vector<std::string> kTriggers{"continuous", "on_command"};
const std::vector<std::string> kMotions{"fixed", "line", "circle", "figure_eight", "random_walk"};
const std::vector<std::string> kTargetShows{"face", "chessboard"};
const std::vector<std::string> kProfiles{"ideal", "seed-like"};
const std::vector<std::string> kSimTimestamps{"exposure", "arrival"};
const std::vector<std::string> kModes{"gradual", "geometric", "fuzzy", "pursuit", "manual"};

// scheme://host[:port], nothing after: how a browser writes an Origin header. The scheme may be
// left out (host[:port]: either of http and https).
const std::regex kOriginPattern(R"(^([A-Za-z][A-Za-z0-9+.-]*://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+)(:[0-9]{1,5})?/?$)");
// A host name or address; a port after it is allowed and ignored (a Host is matched by name).
const std::regex kHostNamePattern(R"(^(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*\.?)(:[0-9]{1,5})?$)");

// Longer than any host[:port] or origin can be (a DNS name is at most 253 bytes). Checked before
// the pattern: libstdc++'s std::regex recurses once per character or so, and a name of some tens
// of kilobytes in the file overflowed the stack (a segfault at start or in --check-config instead
// of a refusal; found with tests/fuzz/fuzz_config, its corpus keeps the input).
constexpr std::size_t kMaxNameBytes = 300;

std::vector<std::string> readStrings(JsonReader& r, const std::string& key, const std::regex& pattern,
                                     const std::string& what) {
  std::vector<std::string> out;
  const json* list = r.array(key);
  if (list == nullptr) return out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& item = (*list)[i];
    if (item.is_string() && item.get<std::string>().size() > kMaxNameBytes) {
      r.fail(key, "element " + std::to_string(i) + " is over " + std::to_string(kMaxNameBytes) + " bytes, longer than " +
                      what + " can be");
    }
    if (!item.is_string() || !std::regex_match(item.get<std::string>(), pattern)) {
      r.fail(key, "element " + std::to_string(i) + " (" + config_detail::show(item) + ") is not " + what);
    }
    out.push_back(item.get<std::string>());
  }
  return out;
}

void readAccess(JsonReader& r, HttpConfig& http) {
  if (r.has("token")) {
    // The value is a secret: refusals say what is wrong with it, never what it is.
    const json& value = r.raw("token");
    if (!value.is_string()) r.fail("token", "must be a string");
    http.token = value.get<std::string>();
    if (http.token == kRedacted) {
      r.fail("token", "\"(set)\" is how the effective configuration hides a token, not a token; give the real one");
    }
    if (!http.token.empty() && !isValidToken(http.token)) {
      r.fail("token", "must be visible ASCII characters without spaces");
    }
  }
  r.string("token_file", http.token_file, true);
  if (!http.token.empty() && !http.token_file.empty()) {
    r.fail("token_file", "give http.token or http.token_file, not both");
  }
  r.boolean("generate_token", http.generate_token);
  if (http.generate_token && http.token_file.empty()) {
    r.fail("generate_token", "needs http.token_file: where the generated token is kept");
  }
  r.boolean("protect_viewing", http.protect_viewing);
  http.allowed_hosts = readStrings(r, "allowed_hosts", kHostNamePattern, "a host name");
  http.allowed_origins = readStrings(r, "allowed_origins", kOriginPattern, "an origin [scheme://]host[:port]");
  http.cors_origins = readStrings(r, "cors_origins", kOriginPattern, "an origin [scheme://]host[:port]");
  r.number("rate_limit_per_s", http.rate_limit_per_s, 0, 1e6);
  r.number("rate_limit_burst", http.rate_limit_burst, 1, 1e6);
}

void readHttp(JsonReader r, HttpConfig& http) {
  r.string("bind", http.bind);
  r.integer("port", http.port, 0, 65535);
  r.integer("max_stream_clients", http.max_stream_clients, 1, 1024);
  r.string("web_root", http.web_root, true);
  r.integer("max_queued_connections", http.max_queued_connections, 0, 100000);
  r.integer("idle_timeout_s", http.idle_timeout_s, 1, 3600);
  readAccess(r, http);
  r.finish();
}

CameraCalibration readCalibration(JsonReader r) {
  CameraCalibration c;
  for (const char* key : {"fx", "fy", "cx", "cy"}) {
    if (!r.has(key)) r.fail(key, "is required in a calibration");
  }
  r.number("fx", c.fx, 1e-6, kHuge);
  r.number("fy", c.fy, 1e-6, kHuge);
  r.number("cx", c.cx, -kHuge, kHuge);
  r.number("cy", c.cy, -kHuge, kHuge);
  if (const json* d = r.array("distortion")) {
    if (d->size() != 4 && d->size() != 5 && d->size() != 8) {
      r.fail("distortion", "needs 4, 5 or 8 coefficients, got " + std::to_string(d->size()));
    }
    for (size_t i = 0; i < d->size(); ++i) {
      if (!(*d)[i].is_number()) r.fail("distortion", "element " + std::to_string(i) + " is not a number");
      c.distortion.push_back((*d)[i].get<double>());
    }
  }
  r.finish();
  return c;
}

// A latency in ms, or null for unknown.
std::optional<double> readLatency(const json& value, const std::string& path) {
  if (value.is_null()) return std::nullopt;
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw ConfigError(path + ": " + value.dump() + " is not a number of milliseconds (or null)");
  }
  const double ms = value.get<double>();
  if (ms < 0 || ms > 10000) throw ConfigError(path + ": " + value.dump() + " is outside 0..10000");
  return ms;
}

// cameras.latency_ms: one number for both cameras, or {"left": ms, "right": ms}.
void readLatencies(JsonReader& r, CamerasConfig& cameras) {
  if (!r.has("latency_ms")) return;
  const std::string path = r.pathOf("latency_ms");
  const json& value = r.raw("latency_ms");
  if (!value.is_object()) {
    cameras.left_latency_ms = cameras.right_latency_ms = readLatency(value, path);
    return;
  }
  JsonReader lr(value, path);
  if (lr.has("left")) cameras.left_latency_ms = readLatency(lr.raw("left"), lr.pathOf("left"));
  if (lr.has("right")) cameras.right_latency_ms = readLatency(lr.raw("right"), lr.pathOf("right"));
  lr.finish();
}

void readCameras(JsonReader r, CamerasConfig& cameras) {
  r.string("left", cameras.left);
  r.string("right", cameras.right);
  r.integer("width", cameras.width, 16, 8192);
  r.integer("height", cameras.height, 16, 8192);
  r.number("fps", cameras.fps, 0.1, 240);
  r.number("hfov_deg", cameras.hfov_deg, 1, 179);
  if (const json* c = r.object("calibration")) {
    JsonReader cr(*c, r.pathOf("calibration"));
    if (const json* l = cr.object("left")) cameras.left_calibration = readCalibration(JsonReader(*l, cr.pathOf("left")));
    if (const json* rr = cr.object("right")) cameras.right_calibration = readCalibration(JsonReader(*rr, cr.pathOf("right")));
    cr.finish();
  }
  readLatencies(r, cameras);
  r.finish();
}

void readJoint(JsonReader r, JointConfig& j) {
  r.integer("channel", j.channel, 0, 23);
  r.integer("neutral_qus", j.neutral_qus, 1, 16383);
  r.integer("min_qus", j.min_qus, 1, 16383);
  r.integer("max_qus", j.max_qus, 1, 16383);
  r.number("qus_per_degree", j.qus_per_degree, 1e-3, 1000);
  if (r.has("direction")) {
    r.integer("direction", j.direction, -1, 1);
    if (j.direction == 0) r.fail("direction", "0 is neither 1 nor -1");
  }
  r.number("speed_deg_s", j.speed_deg_s, 0, 100000);
  r.number("accel_deg_s2", j.accel_deg_s2, 0, 1e7);
  r.number("deadband_qus", j.deadband_qus, 0, 1000);
  r.number("servo_speed_deg_s", j.servo_speed_deg_s, 1, 100000);
  if (j.min_qus > j.max_qus) {
    r.fail(r.has("min_qus") ? "min_qus" : "max_qus",
           std::to_string(r.has("min_qus") ? j.min_qus : j.max_qus) +
               (r.has("min_qus") ? " is above max_qus " + std::to_string(j.max_qus)
                                 : " is below min_qus " + std::to_string(j.min_qus)));
  }
  if (j.neutral_qus < j.min_qus || j.neutral_qus > j.max_qus) {
    r.fail("neutral_qus", std::to_string(j.neutral_qus) + " is outside min_qus..max_qus " +
                              std::to_string(j.min_qus) + ".." + std::to_string(j.max_qus));
  }
  r.finish();
}

void readServos(JsonReader r, ServosConfig& servos) {
  r.string("device", servos.device);
  if (int i = r.choice("model", kModels); i >= 0) servos.model = static_cast<MaestroModel>(i);
  if (int i = r.choice("protocol", kProtocols); i >= 0) servos.protocol = static_cast<MaestroProtocol>(i);
  r.integer("device_number", servos.device_number, 0, 127);
  if (int i = r.choice("on_exit", kOnExit); i >= 0) servos.on_exit = static_cast<OnExit>(i);
  r.integer("read_timeout_ms", servos.read_timeout_ms, 1, 60000);
  if (const json* joints = r.object("joints")) {
    JsonReader jr(*joints, r.pathOf("joints"));
    for (Joint joint : kAllJoints) {
      if (const json* j = jr.object(jointName(joint))) {
        readJoint(JsonReader(*j, jr.pathOf(jointName(joint))), servos.joint(joint));
      }
    }
    jr.finish();
    const int channels = servos.model == MaestroModel::Micro6 ? 6 : servos.model == MaestroModel::Mini12 ? 12
                         : servos.model == MaestroModel::Mini18 ? 18 : 24;
    for (Joint a : kAllJoints) {
      const std::string path = jr.pathOf(jointName(a)) + ".channel";
      if (servos.joint(a).channel >= channels) {
        throw ConfigError(path + ": " + std::to_string(servos.joint(a).channel) +
                          " is not a channel of a Maestro with " + std::to_string(channels));
      }
      for (Joint b : kAllJoints) {
        if (static_cast<int>(b) < static_cast<int>(a) && servos.joint(a).channel == servos.joint(b).channel) {
          throw ConfigError(path + ": " + std::to_string(servos.joint(a).channel) +
                            " is already the channel of " + jointName(b));
        }
      }
    }
  }
  r.finish();
}

void readControl(JsonReader r, ControlConfig& c) {
  r.string("mode", c.mode);
  bool known = false;
  std::string modes;
  for (const auto& m : kModes) {
    known = known || m == c.mode;
    modes += (modes.empty() ? "" : ", ") + m;
  }
  if (!known) r.fail("mode", "\"" + c.mode + "\" is not one of " + modes);
  if (int i = r.choice("geometric_trigger", kTriggers); i >= 0) c.geometric_trigger = static_cast<GeometricTrigger>(i);
  r.number("gradual_gain_qus_per_px", c.gradual_gain_qus_per_px, 0.001, 100);
  r.number("converge_tolerance_px", c.converge_tolerance_px, 0.05, 100);
  r.number("settle_margin_s", c.settle_margin_s, 0, 5);
  r.number("initial_depth_mm", c.initial_depth_mm, 0, 100000);
  r.boolean("geometric_tilt", c.geometric_tilt);
  r.integer("lost_after_frames", c.lost_after_frames, 1, 10000);
  r.integer("depth_history", c.depth_history, 1, 100000);
  r.finish();
}

void readDetector(JsonReader r, DetectorConfig& d) {
  r.string("cascade", d.cascade);
  r.number("scale_factor", d.scale_factor, 1.001, 4);
  r.integer("min_neighbors", d.min_neighbors, 0, 100);
  r.integer("min_size_px", d.min_size_px, 1, 4096);
  r.boolean("canny_pruning", d.canny_pruning);
  r.boolean("tracking", d.tracking);
  r.finish();
}

void readSim(JsonReader r, SimConfig& s) {
  if (r.choice("profile", kProfiles) >= 0) r.string("profile", s.profile);
  r.unsignedInteger("seed", s.seed);
  r.boolean("realtime", s.realtime);
  r.integer("latency_frames", s.latency_frames, 0, 100);
  r.number("latency_ms", s.latency_ms, 0, 10000);
  if (int i = r.choice("timestamps", kSimTimestamps); i >= 0) s.stamp_exposure = i == 0;
  if (r.has("noise_sigma")) { double v = 0; r.number("noise_sigma", v, 0, 100); s.noise_sigma = v; }
  if (r.has("blur_sigma")) { double v = 0; r.number("blur_sigma", v, 0, 50); s.blur_sigma = v; }
  r.string("face_image", s.face_image, true);
  r.number("face_width_mm", s.face_width_mm, 10, 2000);
  r.string("maestro_pty", s.maestro_pty, true);
  if (const json* t = r.object("target")) {
    JsonReader tr(*t, r.pathOf("target"));
    if (int i = tr.choice("motion", kMotions); i >= 0) s.target.motion = static_cast<SimMotion>(i);
    if (const json* p = tr.array("position_mm")) {
      if (p->size() != 3) tr.fail("position_mm", "needs [x, y, z], got " + config_detail::show(*p));
      for (int i = 0; i < 3; ++i) {
        if (!(*p)[i].is_number() || !std::isfinite((*p)[i].get<double>())) tr.fail("position_mm", config_detail::show((*p)[i]) + " is not a number");
        s.target.position_mm[i] = (*p)[i].get<double>();
      }
      if (s.target.position_mm[2] <= 0) tr.fail("position_mm", "z must be in front of the head (> 0)");
    }
    tr.number("speed_mm_s", s.target.speed_mm_s, 0, 10000);
    tr.number("width_mm", s.target.width_mm, 0, 10000);
    tr.number("height_mm", s.target.height_mm, 0, 10000);
    if (int i = tr.choice("show", kTargetShows); i >= 0) s.target.show = static_cast<SimTargetShow>(i);
    if (const json* o = tr.array("orientation_deg")) {
      if (o->size() != 3) tr.fail("orientation_deg", "needs [yaw, pitch, roll], got " + config_detail::show(*o));
      const std::array<double, 3> limit{80, 80, 180};  // beyond 80 deg the board is edge on
      for (int i = 0; i < 3; ++i) {
        const json& v = (*o)[i];
        if (!v.is_number() || !std::isfinite(v.get<double>())) tr.fail("orientation_deg", config_detail::show(v) + " is not a number");
        if (std::abs(v.get<double>()) > limit[i]) tr.fail("orientation_deg", config_detail::show(v) + " is beyond +-" + std::to_string(static_cast<int>(limit[i])) + " deg");
        s.target.orientation_deg[i] = v.get<double>();
      }
    }
    tr.finish();
  }
  if (const json* b = r.object("chessboard")) {
    JsonReader br(*b, r.pathOf("chessboard"));
    br.integer("columns", s.chessboard.columns, 2, 40);
    br.integer("rows", s.chessboard.rows, 2, 40);
    br.number("square_mm", s.chessboard.square_mm, 1, 500);
    br.finish();
  }
  if (const json* m = r.object("maestro_limits")) {
    JsonReader mr(*m, r.pathOf("maestro_limits"));
    for (Joint joint : kAllJoints) {
      const json* j = mr.object(jointName(joint));
      if (!j) continue;
      JsonReader jr(*j, mr.pathOf(jointName(joint)));
      StoredChannelLimits& limits = s.maestro_limits[static_cast<int>(joint)];
      jr.integer("min_qus", limits.min_qus, 1, 16383);
      jr.integer("max_qus", limits.max_qus, 1, 16383);
      if (limits.min_qus >= limits.max_qus) {
        jr.fail(jr.has("min_qus") ? "min_qus" : "max_qus",
                std::to_string(limits.min_qus) + ".." + std::to_string(limits.max_qus) + " is not a range (min below max)");
      }
      jr.finish();
    }
    mr.finish();
  }
  r.finish();
}

void readRecordings(JsonReader r, RecordingsConfig& c) {
  r.string("dir", c.dir, true);
  r.number("max_seconds", c.max_seconds, 0.01, 7 * 24 * 3600.0);
  r.integer64("max_bytes", c.max_bytes, 64 * 1024, 1LL << 50);
  r.integer64("max_total_bytes", c.max_total_bytes, 64 * 1024, 1LL << 50);
  r.integer("jpeg_quality", c.jpeg_quality, 1, 100);
  r.integer("queue_frames", c.queue_frames, 1, 10000);
  r.boolean("replay_realtime", c.replay_realtime);
  r.boolean("replay_loop", c.replay_loop);
  if (c.max_bytes > c.max_total_bytes) {
    r.fail(r.has("max_bytes") ? "max_bytes" : "max_total_bytes",
           std::to_string(c.max_bytes) + " (max_bytes) is above max_total_bytes " +
               std::to_string(c.max_total_bytes));
  }
  r.finish();
}

// Both eyes replay the same recording; it drives no real head.
void validateReplay(const Config& config) {
  const auto left = replayFolder(config.cameras.left);
  const auto right = replayFolder(config.cameras.right);
  if (!left && !right) return;
  if (!left || !right) {
    throw ConfigError(std::string("cameras.") + (left ? "right" : "left") +
                      ": one replayed camera needs the other replayed too (both \"replay:DIR\")");
  }
  if (left->empty()) throw ConfigError("cameras.left: \"replay:\" needs a recording folder, replay:DIR");
  if (*left != *right) {
    throw ConfigError("cameras.right: \"" + config.cameras.right +
                      "\" is another recording than cameras.left; both eyes replay one recording");
  }
  if (!config.simulatedServos()) {
    throw ConfigError("servos.device: \"" + config.servos.device +
                      "\" is a real Maestro, but a replayed recording drives no head; use servos.device "
                      "\"sim\" (a dry run)");
  }
}

}  // namespace

Config configFromJson(const json& document) {
  Config config;
  JsonReader r(document, "");
  if (const json* v = r.object("http")) readHttp(JsonReader(*v, "http"), config.http);
  if (const json* v = r.object("cameras")) readCameras(JsonReader(*v, "cameras"), config.cameras);
  if (const json* v = r.object("servos")) readServos(JsonReader(*v, "servos"), config.servos);
  if (const json* v = r.object("rig")) {
    JsonReader rr(*v, "rig");
    rr.number("baseline_mm", config.rig.baseline_mm, 1, 10000);
    rr.number("optical_centre_ahead_mm", config.rig.optical_centre_ahead_mm, -200, 200);
    rr.finish();
  }
  if (const json* v = r.object("control")) readControl(JsonReader(*v, "control"), config.control);
  if (const json* v = r.object("detector")) readDetector(JsonReader(*v, "detector"), config.detector);
  if (const json* v = r.object("sim")) readSim(JsonReader(*v, "sim"), config.sim);
  if (const json* v = r.object("calibration")) {
    JsonReader cr(*v, "calibration");
    cr.string("file", config.calibration.file, true);
    cr.finish();
  }
  if (const json* v = r.object("state")) {
    JsonReader sr(*v, "state");
    sr.string("dir", config.state.dir);
    sr.finish();
  }
  if (const json* v = r.object("recordings")) readRecordings(JsonReader(*v, "recordings"), config.recordings);
  if (const json* v = r.object("mqtt")) config.mqtt = config_detail::readMqtt(JsonReader(*v, "mqtt"));
  r.finish();
  validateConfig(config);
  return config;
}

void validateConfig(const Config& config) {
  const bool sim_left = config.cameras.left == "sim";
  const bool sim_right = config.cameras.right == "sim";
  if (sim_left != sim_right) {
    throw ConfigError(std::string("cameras.") + (sim_left ? "left" : "right") +
                      ": one simulated camera needs the other simulated too (both \"sim\" or neither)");
  }
  if (sim_left && !config.simulatedServos()) {
    throw ConfigError("servos.device: \"" + config.servos.device +
                      "\" is a real Maestro, but simulated cameras render from simulated servos; "
                      "use servos.device \"sim\" or real cameras");
  }
  validateReplay(config);
}

Config loadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot be read");
  json document;
  try {
    document = json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": not valid JSON: " + e.what());
  }
  return configFromJson(document);
}

namespace {
json calibrationToJson(const CameraCalibration& c) {
  return {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"distortion", c.distortion}};
}
}  // namespace

json configToJson(const Config& c) {
  json joints = json::object();
  for (Joint joint : kAllJoints) {
    const JointConfig& j = c.servos.joint(joint);
    joints[jointName(joint)] = {{"channel", j.channel}, {"neutral_qus", j.neutral_qus},
                                {"min_qus", j.min_qus}, {"max_qus", j.max_qus},
                                {"qus_per_degree", j.qus_per_degree}, {"direction", j.direction},
                                {"speed_deg_s", j.speed_deg_s}, {"accel_deg_s2", j.accel_deg_s2},
                                {"deadband_qus", j.deadband_qus},
                                {"servo_speed_deg_s", j.servo_speed_deg_s}};
  }
  json cameras = {{"left", c.cameras.left}, {"right", c.cameras.right}, {"width", c.cameras.width},
                  {"height", c.cameras.height}, {"fps", c.cameras.fps}, {"hfov_deg", c.cameras.hfov_deg}};
  if (c.cameras.left_calibration || c.cameras.right_calibration) {
    json cal = json::object();
    if (c.cameras.left_calibration) cal["left"] = calibrationToJson(*c.cameras.left_calibration);
    if (c.cameras.right_calibration) cal["right"] = calibrationToJson(*c.cameras.right_calibration);
    cameras["calibration"] = cal;
  }
  const auto latency = [](const std::optional<double>& ms) { return ms ? json(*ms) : json(nullptr); };
  cameras["latency_ms"] = {{"left", latency(c.cameras.left_latency_ms)},
                           {"right", latency(c.cameras.right_latency_ms)}};
  json sim = {{"profile", c.sim.profile}, {"seed", c.sim.seed}, {"realtime", c.sim.realtime},
              {"latency_frames", c.sim.latency_frames}, {"latency_ms", c.sim.latency_ms},
              {"timestamps", kSimTimestamps[c.sim.stamp_exposure ? 0 : 1]},
              {"face_image", c.sim.face_image},
              {"face_width_mm", c.sim.face_width_mm},
              {"maestro_pty", c.sim.maestro_pty},
              {"chessboard", {{"columns", c.sim.chessboard.columns},
                              {"rows", c.sim.chessboard.rows},
                              {"square_mm", c.sim.chessboard.square_mm}}},
              {"target", {{"motion", kMotions[static_cast<int>(c.sim.target.motion)]},
                          {"position_mm", c.sim.target.position_mm},
                          {"speed_mm_s", c.sim.target.speed_mm_s},
                          {"width_mm", c.sim.target.width_mm},
                          {"height_mm", c.sim.target.height_mm},
                          {"show", kTargetShows[static_cast<int>(c.sim.target.show)]},
                          {"orientation_deg", c.sim.target.orientation_deg}}}};
  json maestro_limits = json::object();
  for (Joint joint : kAllJoints) {
    const StoredChannelLimits& l = c.sim.maestro_limits[static_cast<int>(joint)];
    maestro_limits[jointName(joint)] = {{"min_qus", l.min_qus}, {"max_qus", l.max_qus}};
  }
  sim["maestro_limits"] = maestro_limits;
  if (c.sim.noise_sigma) sim["noise_sigma"] = *c.sim.noise_sigma;
  if (c.sim.blur_sigma) sim["blur_sigma"] = *c.sim.blur_sigma;
  json out = {
      {"http", {{"bind", c.http.bind}, {"port", c.http.port},
                {"max_stream_clients", c.http.max_stream_clients}, {"web_root", c.http.web_root},
                {"max_queued_connections", c.http.max_queued_connections},
                {"idle_timeout_s", c.http.idle_timeout_s},
                {"token", c.http.token.empty() ? "" : kRedacted},
                {"token_file", c.http.token_file},
                {"generate_token", c.http.generate_token},
                {"protect_viewing", c.http.protect_viewing},
                {"allowed_hosts", c.http.allowed_hosts},
                {"allowed_origins", c.http.allowed_origins},
                {"cors_origins", c.http.cors_origins},
                {"rate_limit_per_s", c.http.rate_limit_per_s},
                {"rate_limit_burst", c.http.rate_limit_burst}}},
      {"cameras", cameras},
      {"servos", {{"device", c.servos.device},
                  {"model", kModels[static_cast<int>(c.servos.model)]},
                  {"protocol", kProtocols[static_cast<int>(c.servos.protocol)]},
                  {"device_number", c.servos.device_number},
                  {"on_exit", kOnExit[static_cast<int>(c.servos.on_exit)]},
                  {"read_timeout_ms", c.servos.read_timeout_ms},
                  {"joints", joints}}},
      {"rig", {{"baseline_mm", c.rig.baseline_mm},
               {"optical_centre_ahead_mm", c.rig.optical_centre_ahead_mm}}},
      {"control", {{"mode", c.control.mode},
                   {"geometric_trigger", kTriggers[static_cast<int>(c.control.geometric_trigger)]},
                   {"gradual_gain_qus_per_px", c.control.gradual_gain_qus_per_px},
                   {"converge_tolerance_px", c.control.converge_tolerance_px},
                   {"settle_margin_s", c.control.settle_margin_s},
                   {"initial_depth_mm", c.control.initial_depth_mm},
                   {"geometric_tilt", c.control.geometric_tilt},
                   {"lost_after_frames", c.control.lost_after_frames},
                   {"depth_history", c.control.depth_history}}},
      {"detector", {{"cascade", c.detector.cascade}, {"scale_factor", c.detector.scale_factor},
                    {"min_neighbors", c.detector.min_neighbors},
                    {"min_size_px", c.detector.min_size_px},
                    {"canny_pruning", c.detector.canny_pruning},
                    {"tracking", c.detector.tracking}}},
      {"sim", sim},
      {"state", {{"dir", c.state.dir}}},
      {"recordings", {{"dir", c.recordings.dir}, {"max_seconds", c.recordings.max_seconds},
                      {"max_bytes", c.recordings.max_bytes},
                      {"max_total_bytes", c.recordings.max_total_bytes},
                      {"jpeg_quality", c.recordings.jpeg_quality},
                      {"queue_frames", c.recordings.queue_frames},
                      {"replay_realtime", c.recordings.replay_realtime},
                      {"replay_loop", c.recordings.replay_loop}}},
      {"calibration", {{"file", c.calibration.file}}},
  };
  if (c.mqtt) out["mqtt"] = config_detail::mqttToJson(*c.mqtt);
  return out;
}

}  // namespace vergence
