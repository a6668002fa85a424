// Chessboard views for procedure 2: held by the operator, turned by the simulator, or read
// from photos.
#include "vergence/calibration/chessboard_capture.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vergence/rig/jpeg_decoder.hpp"

namespace vergence::calibration {

namespace {

namespace fs = std::filesystem;
using Corners = std::vector<cv::Point2f>;

cv::Mat greyOf(const hub::HubFrame& frame, int eye) {
  const cv::Mat& image = eye == 0 ? frame.frame().left.image : frame.frame().right.image;
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image.clone();
  return grey;
}

// Mean distance between two detections of the same board; the detector may number a board
// from either end, so both orders are tried.
double meanDistance(const Corners& a, const Corners& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
  double forward = 0, backward = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    forward += cv::norm(a[i] - b[i]);
    backward += cv::norm(a[i] - b[a.size() - 1 - i]);
  }
  return std::min(forward, backward) / static_cast<double>(a.size());
}

// A loop cycle with the board in view can be slow: the face search finds edges everywhere.
std::shared_ptr<const hub::HubFrame> nextFrame(FrameTap& tap) {
  auto frame = tap.next(5.0);
  if (!frame) throw std::runtime_error("the cameras gave no frame for five seconds");
  return frame;
}

const char* kEyeName[2] = {"left", "right"};

// The simulator's poses, relative to the eye that is to see the board (its optical centre,
// looking ahead): spread over the field out to its corners, where the lens's distortion shows
// and without which k1 trades against fx, and turned both ways by up to 40 degrees, since
// boards facing the camera alone cannot tell the focal length from the distance.
struct BoardPose {
  cv::Vec3d centre_mm;
  std::array<double, 3> orientation_deg;
};
const std::vector<BoardPose> kPoses = {
    {{0, 0, 380}, {0, 0, 0}},         {{0, 0, 420}, {30, 0, 0}},
    {{0, 0, 420}, {-30, 0, 0}},       {{0, 0, 420}, {0, 30, 0}},
    {{0, 0, 420}, {0, -30, 0}},       {{-90, -60, 450}, {20, 20, 10}},
    {{90, -60, 450}, {-20, 20, -10}}, {{-90, 60, 450}, {25, -20, 5}},
    {{90, 60, 450}, {-25, -20, -5}},  {{0, 0, 500}, {35, 15, 20}},
    {{0, 0, 500}, {-15, -35, -20}},   {{-40, 30, 360}, {10, 25, 0}},
    {{0, 0, 450}, {40, 0, 0}},        {{0, 0, 450}, {-40, 0, 0}},
    {{0, 0, 450}, {0, 40, 0}},        {{0, 0, 450}, {0, -40, 0}},
    {{-100, -70, 400}, {10, 10, 0}},  {{100, -70, 400}, {-10, 10, 0}},
    {{-100, 70, 400}, {10, -10, 0}},  {{100, 70, 400}, {-10, -10, 0}},
};

// The face again, where it stood before (or the configured path when it was moving).
struct RestoreTarget {
  rig::SimulationControl& simulation;
  rig::SimulationState before;
  ~RestoreTarget() {
    try {
      SimTargetConfig target;
      target.motion = SimMotion::Fixed;
      target.position_mm = {before.target_mm[0], before.target_mm[1], before.target_mm[2]};
      target.orientation_deg = before.orientation_deg;
      target.show = before.show == "chessboard" ? SimTargetShow::Chessboard : SimTargetShow::Face;
      simulation.setTargetMotion(target);
    } catch (...) {
      // Leaving the board in view is harmless; a destructor must not throw.
    }
  }
};

}  // namespace

ChessboardViews captureHeldBoards(FrameTap& tap, const ChessboardCaptureOptions& options,
                                  const Progress& progress) {
  ChessboardViews views;
  std::array<std::vector<Corners>, 2> kept;
  std::array<Corners, 2> last;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto enough = [&] {
    return static_cast<int>(views[0].size()) >= options.boards &&
           static_cast<int>(views[1].size()) >= options.boards;
  };
  int frames = 0;
  while (!enough() && elapsed() < options.seconds) {
    const auto frame = nextFrame(tap);
    ++frames;
    for (int eye = 0; eye < 2; ++eye) {
      if (static_cast<int>(views[eye].size()) >= options.boards) continue;
      cv::Mat grey = greyOf(*frame, eye);
      Corners corners = findChessboard(grey, options.pattern);
      // Still: found twice in a row at the same place (a moving board blurs, and a frame
      // exposed while it moved would not match its neighbours).
      const bool still = !corners.empty() && meanDistance(corners, last[eye]) < options.still_px;
      last[eye] = corners;
      if (!still) continue;
      const bool fresh = std::all_of(kept[eye].begin(), kept[eye].end(), [&](const Corners& k) {
        return meanDistance(corners, k) >= options.new_pose_px;
      });
      if (!fresh) continue;
      kept[eye].push_back(corners);
      views[eye].push_back({std::string(kEyeName[eye]) + " frame " + std::to_string(frames), grey});
    }
    if (progress) {
      const int have = static_cast<int>(std::min(views[0].size(), views[1].size()));
      progress(std::min(0.9 * have / options.boards, 0.9 * elapsed() / options.seconds),
               "hold the " + std::to_string(options.pattern.columns) + "x" +
                   std::to_string(options.pattern.rows) +
                   " chessboard still in view of both cameras, then move it to a new place and "
                   "tilt; boards kept: left " +
                   std::to_string(views[0].size()) + ", right " + std::to_string(views[1].size()) +
                   " of " + std::to_string(options.boards));
    }
  }
  return views;
}

ChessboardViews captureSimulatedBoards(FrameTap& tap, rig::SimulationControl& simulation,
                                       double baseline_mm, const ChessboardCaptureOptions& options,
                                       const Progress& progress) {
  ChessboardViews views;
  RestoreTarget restore{simulation, simulation.simulationState()};
  const int steps = static_cast<int>(kPoses.size()) * 2;
  int step = 0;
  for (int eye = 0; eye < 2; ++eye) {
    const double eye_x = (eye == 0 ? -0.5 : 0.5) * baseline_mm;
    for (std::size_t p = 0; p < kPoses.size(); ++p, ++step) {
      if (static_cast<int>(views[eye].size()) >= options.boards) break;
      if (progress) {
        progress(0.9 * step / steps, std::string("simulated board at pose ") +
                                         std::to_string(p + 1) + " before the " + kEyeName[eye] +
                                         " eye");
      }
      SimTargetConfig target;
      target.motion = SimMotion::Fixed;
      target.show = SimTargetShow::Chessboard;
      target.position_mm = {kPoses[p].centre_mm[0] + eye_x, kPoses[p].centre_mm[1],
                            kPoses[p].centre_mm[2]};
      target.orientation_deg = kPoses[p].orientation_deg;
      simulation.setTargetMotion(target);
      // Whatever the cameras' latency: the board is in place when two frames in a row show it
      // at the same place (a dozen frames at most; a pose the eye cannot see is skipped).
      Corners last;
      for (int look = 0; look < 12; ++look) {
        const auto frame = nextFrame(tap);
        cv::Mat grey = greyOf(*frame, eye);
        Corners corners = findChessboard(grey, options.pattern);
        if (!corners.empty() && meanDistance(corners, last) < options.still_px) {
          views[eye].push_back({std::string(kEyeName[eye]) + " pose " + std::to_string(p + 1), grey});
          break;
        }
        last = std::move(corners);
      }
    }
  }
  return views;
}

ChessboardViews readBoardPhotos(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw std::runtime_error(folder + ": not a folder");
  std::array<std::vector<fs::path>, 2> paths;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".jpg" && extension != ".jpeg") continue;
    for (int eye = 0; eye < 2; ++eye) {
      if (name.rfind(kEyeName[eye], 0) == 0) paths[eye].push_back(entry.path());
    }
  }
  if (paths[0].empty() && paths[1].empty()) {
    throw std::runtime_error(folder + ": no left*.jpg or right*.jpg photos in it");
  }
  ChessboardViews views;
  rig::JpegDecoder decoder;
  for (int eye = 0; eye < 2; ++eye) {
    std::sort(paths[eye].begin(), paths[eye].end());
    for (const fs::path& path : paths[eye]) {
      std::ifstream in(path, std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                            std::istreambuf_iterator<char>());
      cv::Mat image;
      try {
        image = decoder.decode(bytes.data(), bytes.size());
      } catch (const rig::JpegDecodeError& e) {
        throw std::runtime_error(path.string() + ": " + e.what());
      }
      cv::Mat grey;
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      views[eye].push_back({path.filename().string(), grey});
    }
  }
  return views;
}

}  // namespace vergence::calibration
