// The recording folder's layout and one line of its frame log, written and read in this one
// place so the recorder and the replay source cannot disagree. docs/recordings.md describes it.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "vergence/rig/camera_timing.hpp"
#include "vergence/rig/servo_controller.hpp"

namespace vergence::rig {

// session.json "format": a reader refuses a newer one (it cannot know what changed).
inline constexpr int kRecordingFormat = 1;
inline constexpr const char* kLeftStreamFile = "left.mjpeg";
inline constexpr const char* kRightStreamFile = "right.mjpeg";
inline constexpr const char* kFrameLogFile = "frames.jsonl";
inline constexpr const char* kSessionFile = "session.json";

const char* streamFile(int eye);  // 0 left, 1 right

// Where one eye's JPEG of a stereo frame lies in its .mjpeg, and when it was exposed.
struct RecordedImage {
  double t_s = 0;            // exposure time on the recording rig's clock
  std::uint64_t offset = 0;  // bytes from the start of the .mjpeg
  std::uint64_t length = 0;
  std::uint64_t sequence = 0;  // the camera's own frame number
  // How the recording rig knew t_s, so that a replay's loop trusts it as the recording's did
  // (a frame taken while the horns moved is measured only from exact stamps). Absent in
  // recordings made before it was kept: those replay as arrival stamps.
  std::optional<TimestampSource> timestamp_source;
  double timing_uncertainty_s = 0;
};

struct RecordedFace {
  cv::Rect2d box;
  cv::Point2d centre;
  bool tracked = false;
};

// One stereo frame as the loop saw it and what it decided: one line of frames.jsonl.
struct RecordedFrame {
  std::uint64_t frame = 0;  // the loop's frame counter
  std::array<RecordedImage, 2> eyes;
  std::string mode;
  bool processed = false;  // searched and controlled (else skipped while the servos settled)
  bool converged = false;
  JointPositions targets_qus{};           // commanded after this frame
  std::array<double, 4> predicted_deg{};  // modelled horn angles at the exposure
  std::array<std::optional<RecordedFace>, 2> faces;
  std::optional<double> depth_mm;
  std::optional<double> depth_sigma_mm;

  double timeS() const { return std::min(eyes[0].t_s, eyes[1].t_s); }
};

nlohmann::json toJson(const RecordedFrame& frame);
// Throws std::invalid_argument naming the key that is missing or of the wrong kind.
RecordedFrame recordedFrameFromJson(const nlohmann::json& line);

}  // namespace vergence::rig
