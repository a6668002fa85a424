// Writing a depth run's files.
#include "vergence/experiment/report_files.hpp"

#include <fstream>
#include <stdexcept>

#include "vergence/experiment/depth_figures.hpp"
#include "vergence/experiment/depth_report.hpp"

namespace vergence::experiment {

namespace {

std::string slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_';
    out += keep ? c : '-';
  }
  return out;
}

}  // namespace

std::string runFolderName(const DepthSummary& s) {
  std::string name = s.mode + "-" + std::to_string(static_cast<int>(s.baseline_mm + 0.5)) + "mm";
  if (!s.label.empty()) name += "-" + s.label;
  return slug(name);
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void writeRunFiles(const std::filesystem::path& folder, const RunOutput& run) {
  std::filesystem::create_directories(folder);
  writeTextFile(folder / "result.json",
                resultJson(run.result, run.summary)
                        .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                    "\n");
  writeTextFile(folder / "trials.csv", trialsCsv(run.result));
  writeTextFile(folder / "summary.csv", summaryCsv(run.summary));
  writeTextFile(folder / "table.txt", depthTable(run.summary));
  writeTextFile(folder / "figure_4_2.svg", meanErrorFigureSvg(run.summary));
}

void writeOverviewFiles(const std::filesystem::path& folder, const std::vector<RunOutput>& runs) {
  std::filesystem::create_directories(folder);
  std::vector<DepthSummary> summaries;
  nlohmann::json all = nlohmann::json::array();
  std::string tables;
  for (const RunOutput& run : runs) {
    summaries.push_back(run.summary);
    nlohmann::json entry = summaryJson(run.summary);
    entry["folder"] = run.name;
    entry["complete"] = run.result.complete;
    entry["elapsed_s"] = run.result.elapsed_s;
    all.push_back(entry);
    tables += depthTable(run.summary) + "\n";
  }
  tables += comparisonTable(summaries);
  writeTextFile(folder / "summary.json",
                nlohmann::json{{"protocol", "depth"}, {"runs", all}}.dump(
                    2, ' ', false, nlohmann::json::error_handler_t::replace) +
                    "\n");
  writeTextFile(folder / "tables.txt", tables);
  writeTextFile(folder / "figure_5_1.svg", accuracyFigureSvg(summaries));
}

}  // namespace vergence::experiment
