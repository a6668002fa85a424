// The simulated target's chessboard and its turn: the board's corners sit a square apart on a
// plane through the target point, yaw and pitch turn the edges they say away from the head,
// and the configuration reads, refuses and echoes sim.target.show, orientation_deg and
// sim.chessboard.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "vergence/config/config_loader.hpp"
#include "vergence/sim/chessboard_target.hpp"
#include "vergence/sim/target_view.hpp"

namespace vergence::sim {
namespace {

using nlohmann::json;

TEST(SimChessboardTarget, CornersAreASquareApartAroundTheCentre) {
  const ChessboardTarget board(SimChessboardConfig{9, 6, 25});
  const cv::Vec3d centre(30, -20, 500);
  const std::vector<cv::Vec3d> corners = board.innerCorners(centre, {20, -10, 5});
  ASSERT_EQ(corners.size(), 54u);
  EXPECT_NEAR(cv::norm(corners[1] - corners[0]), 25, 1e-9);
  EXPECT_NEAR(cv::norm(corners[9] - corners[0]), 25, 1e-9);
  // The middle of the inner grid is the board's centre (a 9x6 grid is symmetric about it).
  const cv::Vec3d middle = 0.5 * (corners.front() + corners.back());
  EXPECT_NEAR(cv::norm(middle - centre), 0, 1e-9);
  // Unturned, the rows run to the viewer's right and the board faces the head.
  const std::vector<cv::Vec3d> flat = board.innerCorners({0, 0, 500}, {0, 0, 0});
  EXPECT_NEAR(flat[1][0] - flat[0][0], 25, 1e-9);
  EXPECT_NEAR(flat[9][1] - flat[0][1], 25, 1e-9);
  EXPECT_NEAR(flat.back()[2], 500, 1e-9);
}

TEST(SimChessboardTarget, YawAndPitchTurnTheirEdgesAway) {
  const cv::Vec3d ahead(0, 0, 600);
  BoardAxes axes = facingAxes(ahead, {30, 0, 0});
  EXPECT_NEAR(axes.right[2], std::sin(30 * M_PI / 180), 1e-12);  // right edge farther
  EXPECT_NEAR(axes.down[2], 0, 1e-12);
  axes = facingAxes(ahead, {0, 30, 0});
  EXPECT_NEAR(-axes.down[2], std::sin(30 * M_PI / 180), 1e-12);  // top edge farther
  EXPECT_NEAR(axes.right[2], 0, 1e-12);
  axes = facingAxes(ahead, {0, 0, 90});
  EXPECT_NEAR(std::abs(axes.right[1]), 1, 1e-12);  // rolled a quarter turn: rows run up or down
  // Off to the side, unturned, it still faces the head: the normal is along the line of sight.
  const cv::Vec3d side(300, -100, 500);
  axes = facingAxes(side, {0, 0, 0});
  EXPECT_NEAR(axes.right.dot(side), 0, 1e-9);
  EXPECT_NEAR(axes.down.dot(side), 0, 1e-9);
  EXPECT_NEAR(axes.right[1], 0, 1e-12);  // rows level
}

TEST(SimChessboardTarget, ConfigReadsRefusesAndEchoes) {
  const Config c = configFromJson(json::parse(R"({"sim": {
      "chessboard": {"columns": 7, "rows": 5, "square_mm": 30},
      "target": {"show": "chessboard", "orientation_deg": [10, -20, 30]}}})"));
  EXPECT_EQ(c.sim.target.show, SimTargetShow::Chessboard);
  EXPECT_EQ(c.sim.target.orientation_deg, (std::array<double, 3>{10, -20, 30}));
  EXPECT_EQ(c.sim.chessboard.columns, 7);
  EXPECT_EQ(c.sim.chessboard.square_mm, 30);
  const json echoed = configToJson(c);
  EXPECT_EQ(echoed["sim"]["target"]["show"], "chessboard");
  EXPECT_EQ(echoed["sim"]["chessboard"]["rows"], 5);
  EXPECT_EQ(configFromJson(echoed).sim.target.orientation_deg, c.sim.target.orientation_deg);
  EXPECT_EQ(configFromJson(json::object()).sim.target.show, SimTargetShow::Face);

  const auto refusal = [](const char* text) {
    try {
      configFromJson(json::parse(text));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(refusal(R"({"sim": {"target": {"show": "cube"}}})").find("sim.target.show"),
            std::string::npos);
  const std::string edge_on = refusal(R"({"sim": {"target": {"orientation_deg": [85, 0, 0]}}})");
  EXPECT_NE(edge_on.find("sim.target.orientation_deg"), std::string::npos) << edge_on;
  EXPECT_NE(edge_on.find("85"), std::string::npos) << edge_on;
  EXPECT_NE(refusal(R"({"sim": {"target": {"orientation_deg": [0, 0]}}})").find("orientation_deg"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"sim": {"chessboard": {"columns": 1}}})").find("sim.chessboard.columns"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"sim": {"chessboard": {"size": 3}}})").find("sim.chessboard.size"),
            std::string::npos);
}

}  // namespace
}  // namespace vergence::sim
