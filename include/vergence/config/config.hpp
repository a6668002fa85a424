// Typed configuration: every key of the JSON file as a struct member with its default.
// Components receive these structs, never raw JSON; config_loader.hpp fills them strictly.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vergence {

// The four joints in the order the contract lists them.
enum class Joint { Pan = 0, Tilt = 1, Left = 2, Right = 3 };
inline constexpr std::array<Joint, 4> kAllJoints{Joint::Pan, Joint::Tilt, Joint::Left, Joint::Right};
const char* jointName(Joint joint);
std::optional<Joint> jointFromName(const std::string& name);

struct HttpConfig {
  std::string bind = "127.0.0.1";
  int port = 8080;
  int max_stream_clients = 64;  // beyond this a stream request answers 503
  std::string web_root;         // empty: the installed or source web/ folder
  int max_queued_connections = 64;  // waiting for a busy worker pool; beyond: 503 at once
  int idle_timeout_s = 5;       // a connection silent this long (keep-alive, slow read) is closed
  // Access (CONTRACT.md "Access"). The token is a secret: echoed as "(set)", never logged.
  std::string token;            // empty: no token (only a loopback bind may run without one)
  std::string token_file;       // its first line is the token; VERGENCE_TOKEN overrides both
  bool generate_token = false;  // token_file missing at start: made (random, 0600), shown once
  bool protect_viewing = false; // every GET but /api/health needs the token too
  std::vector<std::string> allowed_hosts;    // DNS names a Host may carry besides ours
  std::vector<std::string> allowed_origins;  // origins besides our own that may change things
  std::vector<std::string> cors_origins;     // origins that get CORS headers (and may change)
  double rate_limit_per_s = 200;   // changes per second per client address; 0: no limit
  double rate_limit_burst = 400;   // changes at once before the rate applies
};

// Pinhole calibration of one camera; replaces the FoV model when present.
struct CameraCalibration {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  // OpenCV order k1 k2 p1 p2 [k3 ...]
};

struct CamerasConfig {
  std::string left = "sim";
  std::string right = "sim";
  int width = 640;
  int height = 480;
  double fps = 30.0;
  double hfov_deg = 75.0;
  std::optional<CameraCalibration> left_calibration;
  std::optional<CameraCalibration> right_calibration;
  // Each camera's delay beyond its source's own stamp (the whole exposure-to-arrival delay for
  // a source without stamps); nullopt: unknown. Calibration may measure it at run time.
  std::optional<double> left_latency_ms;
  std::optional<double> right_latency_ms;
};

struct JointConfig {
  int channel = 0;
  int neutral_qus = 5984;
  int min_qus = 3968;
  int max_qus = 8000;
  double qus_per_degree = 44.8;
  int direction = 1;            // +1 or -1: sign between position and the contract's angle
  double speed_deg_s = 0;       // Maestro speed limit, 0 = unlimited
  double accel_deg_s2 = 0;      // Maestro acceleration limit, 0 = unlimited
  double deadband_qus = 16;     // the horn ignores smaller changes (HXT900: about 4 us)
  double servo_speed_deg_s = 500;  // the horn's own slew rate (HXT900: 0.12 s / 60 deg)
};

enum class MaestroModel { Micro6, Mini12, Mini18, Mini24 };
enum class MaestroProtocol { Compact, Pololu };
enum class OnExit { Off, Neutral, Hold };

struct ServosConfig {
  std::string device = "sim";
  MaestroModel model = MaestroModel::Micro6;
  MaestroProtocol protocol = MaestroProtocol::Compact;
  int device_number = 12;       // Pololu protocol device number
  OnExit on_exit = OnExit::Off;
  int read_timeout_ms = 200;    // a silent device is an error after this long
  std::array<JointConfig, 4> joints{};  // indexed by Joint
  const JointConfig& joint(Joint j) const { return joints[static_cast<int>(j)]; }
  JointConfig& joint(Joint j) { return joints[static_cast<int>(j)]; }
};

// The seed's four joints on channels 0..3: HXT900 limits and its mounting signs (the left
// eye reversed: a face right of centre lowers both eye servos' positions).
ServosConfig defaultServos();

struct RigConfig {
  double baseline_mm = 100.0;
  // How far each camera's optical centre sits ahead of its vergence servo's axis (a ruler
  // reading; the contract's head has 0).
  double optical_centre_ahead_mm = 0.0;
};

enum class GeometricTrigger { Continuous, OnCommand };

struct ControlConfig {
  std::string mode = "geometric";  // gradual | geometric | manual (and later modes)
  GeometricTrigger geometric_trigger = GeometricTrigger::Continuous;
  double gradual_gain_qus_per_px = 1.0;  // the seed's equation 3.2: 1 qus per pixel
  double converge_tolerance_px = 2.0;    // both eyes within this of the centre = on target
  double settle_margin_s = 0.04;         // added to the motion model's arrival time
  double initial_depth_mm = 0;           // 0: none; the camera model needs no prior depth
  bool geometric_tilt = true;            // tilt by the camera model, not pixel steps
  int lost_after_frames = 10;            // frames without a face before the target is lost
  int depth_history = 300;               // samples kept for the plot
};

struct DetectorConfig {
  std::string cascade = "haarcascade_frontalface_alt.xml";  // file name in the cascade dir, or a path
  double scale_factor = 1.1;
  int min_neighbors = 2;
  int min_size_px = 20;
  bool canny_pruning = true;
  bool tracking = true;  // search a window around the predicted face first
};

enum class SimMotion { Fixed, Line, Circle, FigureEight, RandomWalk };
// What the target board shows: the face photo, or a chessboard for procedure 2.
enum class SimTargetShow { Face, Chessboard };

struct SimTargetConfig {
  SimMotion motion = SimMotion::RandomWalk;
  std::array<double, 3> position_mm{0, 0, 600};  // start / centre of the path
  double speed_mm_s = 100;
  double width_mm = 300;   // path extent (line length, circle diameter, figure-eight width)
  double height_mm = 150;  // figure-eight height
  SimTargetShow show = SimTargetShow::Face;
  // The board turned from facing the head: yaw about its vertical axis (positive: its right
  // edge away), pitch about its horizontal axis (positive: its top edge away), roll in its plane.
  std::array<double, 3> orientation_deg{0, 0, 0};
};

// The simulated chessboard: inner corners along and down it, and the square's side.
struct SimChessboardConfig {
  int columns = 9;
  int rows = 6;
  double square_mm = 25;
};

// The range a Maestro channel keeps in its own settings; it clamps every target to it,
// silently. The factory default is 992..2000 us.
struct StoredChannelLimits {
  int min_qus = 3968;
  int max_qus = 8000;
};

struct SimConfig {
  std::string profile = "ideal";  // ideal | seed-like
  unsigned seed = 1;
  bool realtime = true;           // false: stepped, a simulated clock as fast as possible
  int latency_frames = 0;         // the cameras' true latency in whole frames (added to latency_ms)
  double latency_ms = 0;          // the cameras' true latency: exposure to delivery
  bool stamp_exposure = true;     // timestamps "exposure" (as a driver) or "arrival" (none given)
  std::optional<double> noise_sigma;  // overrides the profile's pixel noise
  std::optional<double> blur_sigma;   // overrides the profile's blur
  std::string face_image;         // empty: tests/data/astronaut-head.png next to the sources
  double face_width_mm = 150;     // the detector's box on the billboard
  SimChessboardConfig chessboard;
  SimTargetConfig target;
  std::array<StoredChannelLimits, 4> maestro_limits{};  // per joint, on its channel
  // Non-empty: the simulated Maestro is served on a pseudo-terminal linked here as well, for
  // another program to drive this simulated head as a real one (a second server's
  // servos.device, with this server's streams as its cameras).
  std::string maestro_pty;
};

// What must outlive the process (calibration, recordings, a generated token) lives under one
// folder, which the container mounts as a volume; the image root stays read-only.
struct StateConfig {
  std::string dir = "state";  // relative paths are from the working directory
};

// Recording the cameras and the loop's decisions (POST /api/recordings), and playing a
// recording back as a camera source ("replay:DIR").
struct RecordingsConfig {
  std::string dir;                       // empty: <state.dir>/recordings
  double max_seconds = 600;              // one recording stops when it is this long
  std::int64_t max_bytes = 2LL << 30;    // one recording stops before it grows past this
  std::int64_t max_total_bytes = 20LL << 30;  // all recordings in dir together
  int jpeg_quality = 90;                 // frames whose source gave no JPEG are encoded once
  int queue_frames = 60;                 // stereo frames waiting for the disk; more are dropped
  bool replay_realtime = true;           // false: replay stepped, as fast as the loop runs
  bool replay_loop = true;               // start again at the end of a replayed recording
};

// "replay:DIR" names a recording as a camera source: DIR, else nullopt.
inline constexpr const char* kReplayPrefix = "replay:";
std::optional<std::string> replayFolder(const std::string& source);

struct CalibrationConfig {
  std::string file;  // empty: <state.dir>/calibration.json
};

// MQTT telemetry and control (off when the "mqtt" key is absent): the status on
// <prefix>/status, commands on <prefix>/set/mode, <prefix>/recenter, <prefix>/look, and Home
// Assistant discovery. The password is read from password_file at load and never echoed.
struct MqttConfig {
  std::string host = "127.0.0.1";
  int port = 1883;
  std::string prefix = "vergence";   // topic prefix, no wildcards
  std::string client_id;             // empty: the broker's client library picks one
  std::string username;              // empty: no login
  std::string password_file;         // its first line is the password
  std::string password;              // from password_file; never printed
  double rate_hz = 1.0;              // status publications per second (and on every change)
  std::optional<bool> control;       // unset: on unless an HTTP token is set
  bool discovery = true;             // Home Assistant MQTT discovery
  std::string discovery_prefix = "homeassistant";
  std::string public_url;            // the dashboard's address for others; empty: from http
  std::string device_name = "Vergence head";
  int keepalive_s = 30;
  int reconnect_max_s = 30;          // reconnect backoff doubles from 1 s up to this
};

struct Config {
  HttpConfig http;
  CamerasConfig cameras;
  ServosConfig servos = defaultServos();
  RigConfig rig;
  ControlConfig control;
  DetectorConfig detector;
  SimConfig sim;
  StateConfig state;
  RecordingsConfig recordings;
  CalibrationConfig calibration;
  std::optional<MqttConfig> mqtt;

  bool simulatedServos() const { return servos.device == "sim"; }
  bool simulatedCameras() const { return cameras.left == "sim" || cameras.right == "sim"; }
  bool replayedCameras() const { return replayFolder(cameras.left).has_value(); }
  // The recordings folder: recordings.dir, or <state.dir>/recordings.
  std::string recordingsDir() const;
};

}  // namespace vergence
