// The recorded decisions beside those of a replayed loop, frame by frame (faces found, depth,
// commands) and summed up: what vergence-replay prints. Pure: no files, no loop.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vergence/loop/frame_sink.hpp"
#include "vergence/rig/recording_format.hpp"

namespace vergence::record {

// One side (recorded or replayed) of a frame, reduced to what is compared.
struct Decision {
  std::string mode;
  bool processed = false;
  bool converged = false;
  std::array<std::optional<cv::Point2d>, 2> faces;  // centres, left and right
  std::optional<double> depth_mm;
  rig::JointPositions targets_qus{};
  bool commanded = false;  // the targets changed on this frame
};

struct ReportRow {
  std::size_t line = 0;  // frames.jsonl line
  double t_s = 0;        // since the recording's first frame
  Decision recorded;
  std::optional<Decision> replayed;  // none: the replay did not reach this frame
};

struct SideSummary {
  std::string modes;  // the modes seen, in order ("geometric" or "gradual, manual")
  std::uint64_t processed = 0;
  std::array<std::uint64_t, 2> faces{};  // frames with a face, per eye
  std::uint64_t with_depth = 0;
  std::optional<double> mean_depth_mm;
  std::uint64_t commands = 0;  // frames on which the targets changed
  std::uint64_t converged = 0;
};

struct ReportSummary {
  std::uint64_t frames = 0;    // recorded
  std::uint64_t replayed = 0;  // reached by the replay
  SideSummary recorded, replay;
  std::array<std::uint64_t, 2> faces_both{};    // frames where both sides found the eye's face
  std::array<std::uint64_t, 2> faces_differ{};  // one side found it, the other did not
  std::array<std::optional<double>, 2> face_mean_px;  // mean centre distance where both did
  std::array<std::optional<double>, 2> face_max_px;
  std::uint64_t depth_both = 0;
  std::optional<double> depth_mean_abs_mm;      // mean |recorded - replayed| where both had one
  std::array<double, 4> target_mean_abs_qus{};  // mean |recorded - replayed| target per joint
};

struct ReplayReport {
  std::vector<ReportRow> rows;
  ReportSummary summary;
};

Decision decisionOf(const rig::RecordedFrame& frame);
Decision decisionOf(const loop::Annotations& annotations);

// `replayed[i]` pairs with the recorded frame `replayed_index[i]`.
ReplayReport compareDecisions(const std::vector<rig::RecordedFrame>& recorded,
                              const std::vector<std::pair<std::size_t, Decision>>& replayed);

std::string formatReport(const ReplayReport& report, bool rows = true);
nlohmann::json toJson(const ReplayReport& report);

}  // namespace vergence::record
