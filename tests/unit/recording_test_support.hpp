// Recordings for the tests: a temporary folder, small real JPEGs, and a recording written
// through the real RecordingWriter so the bad-input tests start from a good one and break it.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vergence/hub/jpeg_encoder.hpp"
#include "vergence/record/recording_writer.hpp"
#include "vergence/record/session_document.hpp"

namespace vergence::testing {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "vergence-rec-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A picture that differs per `n`, so frames can be told apart after decoding.
inline cv::Mat testImage(int width, int height, int n) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(30, 60 + 5 * (n % 30), 90));
  cv::rectangle(image, cv::Rect(2 + (n * 3) % (width - 12), 4, 10, 10), cv::Scalar(250, 250, 250),
                cv::FILLED);
  return image;
}

inline std::vector<std::uint8_t> testJpeg(int width, int height, int n) {
  return hub::JpegEncoder::forThisThread().encode(testImage(width, height, n), 90);
}

// `frames` stereo frames 1/30 s apart, JPEGs of width x height; returns the folder.
inline std::string writeTestRecording(const std::filesystem::path& parent, int frames,
                                      int width = 64, int height = 48) {
  const std::string folder = (parent / "rec").string();
  record::SessionStart start{"rec", record::utcNowIso(), width, height, nullptr, 60, 1 << 30};
  record::RecordingWriter writer(folder, record::sessionDocument(Config{}, start));
  for (int i = 0; i < frames; ++i) {
    rig::RecordedFrame f;
    f.frame = static_cast<std::uint64_t>(i + 1);
    f.eyes[0].t_s = 10.0 + i / 30.0;
    f.eyes[1].t_s = 10.0 + i / 30.0 + 0.001;
    f.mode = "manual";
    f.processed = true;
    f.targets_qus = {5984, 5984, 6000 + i, 5968 - i};
    if (i % 2 == 0)
      f.faces[0] = rig::RecordedFace{cv::Rect2d(10, 12, 20, 20), cv::Point2d(20.5, 22.25), i > 0};
    f.depth_mm = 600.0 + i;
    writer.append(testJpeg(width, height, 2 * i), testJpeg(width, height, 2 * i + 1), f, 1LL << 40);
  }
  writer.finish(nlohmann::json::object({{"frames", frames}}));
  return folder;
}

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

inline std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

}  // namespace vergence::testing
