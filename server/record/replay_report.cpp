// Recorded and replayed decisions compared (see replay_report.hpp).
#include "vergence/record/replay_report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>

namespace vergence::record {

namespace {

using nlohmann::json;

std::optional<cv::Point2d> centre(const std::optional<rig::RecordedFace>& face) {
  if (!face) return std::nullopt;
  return face->centre;
}

std::optional<cv::Point2d> centre(const std::optional<loop::FaceBox>& face) {
  if (!face) return std::nullopt;
  return face->centre;
}

// Running mean.
struct Mean {
  double sum = 0;
  std::uint64_t n = 0;
  double max = 0;
  void add(double v) {
    sum += v;
    ++n;
    max = std::max(max, v);
  }
  std::optional<double> mean() const { return n ? std::optional(sum / double(n)) : std::nullopt; }
  std::optional<double> largest() const { return n ? std::optional(max) : std::nullopt; }
};

void count(SideSummary& side, const Decision& d, std::map<std::string, int>& seen, Mean& depth) {
  if (!seen.count(d.mode)) {
    side.modes += (side.modes.empty() ? "" : ", ") + d.mode;
    seen[d.mode] = 1;
  }
  side.processed += d.processed;
  for (int eye = 0; eye < 2; ++eye) side.faces[eye] += d.faces[eye].has_value();
  if (d.depth_mm) {
    ++side.with_depth;
    depth.add(*d.depth_mm);
  }
  side.commands += d.commanded;
  side.converged += d.converged;
}

std::string faceText(const std::optional<cv::Point2d>& face) {
  if (!face) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.0f,%.0f", face->x, face->y);
  return text;
}

std::string depthText(const std::optional<double>& depth) {
  if (!depth) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", *depth);
  return text;
}

std::string decisionText(const Decision& d) {
  char text[160];
  std::snprintf(text, sizeof text, "%-9s %c %-9s %-9s %8s %c%5d %5d %5d %5d", d.mode.c_str(),
                d.processed ? (d.converged ? 'C' : ' ') : 's', faceText(d.faces[0]).c_str(),
                faceText(d.faces[1]).c_str(), depthText(d.depth_mm).c_str(),
                d.commanded ? '*' : ' ', d.targets_qus[0], d.targets_qus[1], d.targets_qus[2],
                d.targets_qus[3]);
  return text;
}

json optional(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json faceJson(const std::optional<cv::Point2d>& face) {
  if (!face) return nullptr;
  return {{"cx", face->x}, {"cy", face->y}};
}

json decisionJson(const Decision& d) {
  return {{"mode", d.mode},
          {"processed", d.processed},
          {"converged", d.converged},
          {"faces", {{"left", faceJson(d.faces[0])}, {"right", faceJson(d.faces[1])}}},
          {"depth_mm", optional(d.depth_mm)},
          {"targets_qus", d.targets_qus},
          {"commanded", d.commanded}};
}

json sideJson(const SideSummary& s) {
  return {{"modes", s.modes},
          {"processed", s.processed},
          {"faces", {{"left", s.faces[0]}, {"right", s.faces[1]}}},
          {"with_depth", s.with_depth},
          {"mean_depth_mm", optional(s.mean_depth_mm)},
          {"commands", s.commands},
          {"converged", s.converged}};
}

}  // namespace

Decision decisionOf(const rig::RecordedFrame& f) {
  Decision d;
  d.mode = f.mode;
  d.processed = f.processed;
  d.converged = f.converged;
  d.faces = {centre(f.faces[0]), centre(f.faces[1])};
  d.depth_mm = f.depth_mm;
  d.targets_qus = f.targets_qus;
  return d;
}

Decision decisionOf(const loop::Annotations& a) {
  Decision d;
  d.mode = a.mode;
  d.processed = a.processed;
  d.converged = a.converged;
  d.faces = {centre(a.faces[0]), centre(a.faces[1])};
  d.depth_mm = a.depth_mm;
  d.targets_qus = a.targets_qus;
  return d;
}

ReplayReport compareDecisions(const std::vector<rig::RecordedFrame>& recorded,
                              const std::vector<std::pair<std::size_t, Decision>>& replayed) {
  ReplayReport report;
  if (recorded.empty()) return report;
  const double t0 = recorded.front().timeS();
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    ReportRow row;
    row.line = i + 1;
    row.t_s = recorded[i].timeS() - t0;
    row.recorded = decisionOf(recorded[i]);
    row.recorded.commanded = i > 0 && recorded[i].targets_qus != recorded[i - 1].targets_qus;
    report.rows.push_back(std::move(row));
  }
  // The replay starts where the recorded head was.
  rig::JointPositions previous = recorded.front().targets_qus;
  for (const auto& [index, decision] : replayed) {
    if (index >= report.rows.size()) continue;
    Decision d = decision;
    d.commanded = d.targets_qus != previous;
    previous = d.targets_qus;
    report.rows[index].replayed = d;
  }

  ReportSummary& s = report.summary;
  s.frames = recorded.size();
  std::map<std::string, int> seen_recorded, seen_replayed;
  Mean depth_recorded, depth_replayed, depth_diff;
  std::array<Mean, 2> face_diff;
  std::array<Mean, 4> target_diff;
  for (const ReportRow& row : report.rows) {
    count(s.recorded, row.recorded, seen_recorded, depth_recorded);
    if (!row.replayed) continue;
    const Decision& r = *row.replayed;
    ++s.replayed;
    count(s.replay, r, seen_replayed, depth_replayed);
    for (int eye = 0; eye < 2; ++eye) {
      const auto& a = row.recorded.faces[eye];
      const auto& b = r.faces[eye];
      if (a && b) {
        ++s.faces_both[eye];
        face_diff[eye].add(std::hypot(a->x - b->x, a->y - b->y));
      } else if (a.has_value() != b.has_value()) {
        ++s.faces_differ[eye];
      }
    }
    if (row.recorded.depth_mm && r.depth_mm) {
      ++s.depth_both;
      depth_diff.add(std::abs(*row.recorded.depth_mm - *r.depth_mm));
    }
    for (int j = 0; j < 4; ++j)
      target_diff[j].add(std::abs(row.recorded.targets_qus[j] - r.targets_qus[j]));
  }
  s.recorded.mean_depth_mm = depth_recorded.mean();
  s.replay.mean_depth_mm = depth_replayed.mean();
  for (int eye = 0; eye < 2; ++eye) {
    s.face_mean_px[eye] = face_diff[eye].mean();
    s.face_max_px[eye] = face_diff[eye].largest();
  }
  s.depth_mean_abs_mm = depth_diff.mean();
  for (int j = 0; j < 4; ++j) s.target_mean_abs_qus[j] = target_diff[j].mean().value_or(0);
  return report;
}

std::string formatReport(const ReplayReport& report, bool rows) {
  std::string out;
  char line[512];
  if (rows) {
    const char* side = "mode      p L face    R face     depth   pan  tilt  left right";
    std::snprintf(line, sizeof line, "%5s %8s | recorded: %s | replayed: %s\n", "line", "t_s", side,
                  side);
    out += line;
    for (const ReportRow& row : report.rows) {
      std::snprintf(line, sizeof line, "%5zu %8.3f | %s | %s\n", row.line, row.t_s,
                    ("          " + decisionText(row.recorded)).c_str(),
                    row.replayed ? ("          " + decisionText(*row.replayed)).c_str()
                                 : "          (not replayed)");
      out += line;
    }
    out +=
        "(p: s = skipped while the servos settled, C = converged; * = a command changed the "
        "targets)\n\n";
  }
  const ReportSummary& s = report.summary;
  const auto number = [](const std::optional<double>& v, const char* unit) {
    if (!v) return std::string("-");
    char text[48];
    std::snprintf(text, sizeof text, "%.2f %s", *v, unit);
    return std::string(text);
  };
  const auto side = [&](const char* name, const SideSummary& x) {
    std::snprintf(
        line, sizeof line,
        "%-9s mode %s; processed %llu; faces left %llu right %llu; depth on %llu (mean %s); "
        "commands %llu; converged %llu\n",
        name, x.modes.c_str(), (unsigned long long)x.processed, (unsigned long long)x.faces[0],
        (unsigned long long)x.faces[1], (unsigned long long)x.with_depth,
        number(x.mean_depth_mm, "mm").c_str(), (unsigned long long)x.commands,
        (unsigned long long)x.converged);
    out += line;
  };
  std::snprintf(line, sizeof line, "summary: %llu recorded frames, %llu replayed\n",
                (unsigned long long)s.frames, (unsigned long long)s.replayed);
  out += line;
  side("recorded:", s.recorded);
  side("replayed:", s.replay);
  for (int eye = 0; eye < 2; ++eye) {
    std::snprintf(
        line, sizeof line,
        "faces %-5s: both found on %llu frames, centres apart by %s mean, %s at most; found by one "
        "side only on %llu\n",
        eye == 0 ? "left" : "right", (unsigned long long)s.faces_both[eye],
        number(s.face_mean_px[eye], "px").c_str(), number(s.face_max_px[eye], "px").c_str(),
        (unsigned long long)s.faces_differ[eye]);
    out += line;
  }
  std::snprintf(line, sizeof line, "depth: both on %llu frames, apart by %s mean\n",
                (unsigned long long)s.depth_both, number(s.depth_mean_abs_mm, "mm").c_str());
  out += line;
  std::snprintf(line, sizeof line,
                "targets apart by (mean qus): pan %.1f tilt %.1f left %.1f right %.1f\n",
                s.target_mean_abs_qus[0], s.target_mean_abs_qus[1], s.target_mean_abs_qus[2],
                s.target_mean_abs_qus[3]);
  out += line;
  return out;
}

json toJson(const ReplayReport& report) {
  json rows = json::array();
  for (const ReportRow& row : report.rows) {
    rows.push_back({{"line", row.line},
                    {"t_s", row.t_s},
                    {"recorded", decisionJson(row.recorded)},
                    {"replayed", row.replayed ? decisionJson(*row.replayed) : json(nullptr)}});
  }
  const ReportSummary& s = report.summary;
  json faces = json::object();
  for (int eye = 0; eye < 2; ++eye) {
    faces[eye == 0 ? "left" : "right"] = {{"both", s.faces_both[eye]},
                                          {"one_side_only", s.faces_differ[eye]},
                                          {"mean_px", optional(s.face_mean_px[eye])},
                                          {"max_px", optional(s.face_max_px[eye])}};
  }
  json targets = json::object();
  for (Joint joint : kAllJoints)
    targets[jointName(joint)] = s.target_mean_abs_qus[static_cast<int>(joint)];
  return {{"rows", rows},
          {"summary",
           {{"frames", s.frames},
            {"replayed", s.replayed},
            {"recorded", sideJson(s.recorded)},
            {"replay", sideJson(s.replay)},
            {"faces", faces},
            {"depth", {{"both", s.depth_both}, {"mean_abs_mm", optional(s.depth_mean_abs_mm)}}},
            {"targets_mean_abs_qus", targets}}}};
}

}  // namespace vergence::record
