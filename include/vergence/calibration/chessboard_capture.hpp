// Procedure 2's frames: chessboard views for each eye, gathered three ways. On a real head the
// operator holds the board and moves it; every still, new pose the eye sees is kept. On the
// simulated head the procedure turns the simulated board through a spread of poses itself. From
// a folder, the photos someone took before (left*.jpg / right*.jpg, or .png).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "vergence/calibration/chessboard_intrinsics.hpp"
#include "vergence/calibration/frame_tap.hpp"
#include "vergence/calibration/rotation_check.hpp"
#include "vergence/rig/simulation_control.hpp"

namespace vergence::calibration {

struct ChessboardCaptureOptions {
  ChessboardPattern pattern;
  int boards = 15;          // views to keep per eye before the fit starts
  double seconds = 120;     // the operator's time to show them (held boards only)
  // A view is new when its corners lie this far (mean, px) from every view kept so far; a
  // board that moved less since the last look is not still yet.
  double new_pose_px = 25;
  double still_px = 0.5;
};

// Per eye (left, right) the views kept, in the order they were taken.
using ChessboardViews = std::array<std::vector<ChessboardImage>, 2>;

// Watches the cameras until each eye kept `boards` still, distinct views or the time is up.
ChessboardViews captureHeldBoards(FrameTap& tap, const ChessboardCaptureOptions& options,
                                  const Progress& progress = {});

// Shows the simulated target as a chessboard, turns it through a fixed spread of poses in front
// of each eye (`baseline_mm` apart), keeps each still view, and gives the face back afterwards.
ChessboardViews captureSimulatedBoards(FrameTap& tap, rig::SimulationControl& simulation,
                                       double baseline_mm, const ChessboardCaptureOptions& options,
                                       const Progress& progress = {});

// The photos in `folder`: files whose names start with "left" or "right" (jpg, jpeg, png), by
// name. Throws std::runtime_error naming the folder when it holds none.
ChessboardViews readBoardPhotos(const std::string& folder);

}  // namespace vergence::calibration
