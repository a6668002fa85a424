// The stereo choice of one face per eye: confidence, track continuation, stereo agreement.
#include <gtest/gtest.h>

#include "vergence/vision/stereo_face_chooser.hpp"

namespace vergence::vision {
namespace {

using Candidates = std::array<std::vector<Detection>, 2>;
using List = std::vector<Detection>;

const Detection kRealLeft{{300, 200, 80, 80}, 25};
const Detection kRealRight{{260, 202, 82, 82}, 22};
const Detection kFalseSmall{{40, 40, 24, 24}, 3};

TEST(StereoFaceChooser, PrefersTheConsistentConfidentPairOverFalseFaces) {
  // The false face comes last, where the seed's "last one wins" would take it.
  const auto choice = chooseStereoFaces(Candidates{List{kRealLeft, kFalseSmall}, List{kRealRight, kFalseSmall}},
                                        {std::nullopt, std::nullopt});
  ASSERT_TRUE(choice[0] && choice[1]);
  EXPECT_EQ(*choice[0], 0u);
  EXPECT_EQ(*choice[1], 0u);
}

TEST(StereoFaceChooser, AFalseFaceInOneEyeDoesNotBreakThePair) {
  const auto choice = chooseStereoFaces(Candidates{List{kFalseSmall, kRealLeft}, List{kRealRight}},
                                        {std::nullopt, std::nullopt});
  ASSERT_TRUE(choice[0] && choice[1]);
  EXPECT_EQ(*choice[0], 1u);
}

TEST(StereoFaceChooser, TheTrackWinsOverAnEquallyConfidentStranger) {
  // Two similar faces in both eyes; the track says which one we follow.
  const Detection other_left{{60, 210, 80, 80}, 25};
  const Detection other_right{{20, 212, 80, 80}, 25};
  const FacePrediction left_track{{340, 240}, 80, {4, 4}, 4};
  const FacePrediction right_track{{301, 243}, 82, {4, 4}, 4};
  const auto choice = chooseStereoFaces(Candidates{List{other_left, kRealLeft}, List{other_right, kRealRight}},
                                        {left_track, right_track});
  ASSERT_TRUE(choice[0] && choice[1]);
  EXPECT_EQ(*choice[0], 1u);
  EXPECT_EQ(*choice[1], 1u);
}

TEST(StereoFaceChooser, BoxesAtDifferentHeightsOrSizesDoNotPair) {
  ChooserWeights w;
  EXPECT_GT(stereoAgreement(kRealLeft.box, kRealRight.box, w), 0.8);
  EXPECT_EQ(stereoAgreement(kRealLeft.box, cv::Rect(260, 300, 80, 80), w), 0.0);
  EXPECT_EQ(stereoAgreement(kRealLeft.box, cv::Rect(260, 200, 160, 160), w), 0.0);
}

TEST(StereoFaceChooser, TrackContinuationFallsOffWithDistance) {
  const FacePrediction p{{340, 240}, 80, {3, 3}, 3};
  ChooserWeights w;
  EXPECT_GT(trackContinuation(kRealLeft.box, p, w), 0.9);
  EXPECT_EQ(trackContinuation(cv::Rect(100, 100, 80, 80), p, w), 0.0);
}

TEST(StereoFaceChooser, NothingToChooseChoosesNothing) {
  const auto choice = chooseStereoFaces(Candidates{}, {std::nullopt, std::nullopt});
  EXPECT_FALSE(choice[0]);
  EXPECT_FALSE(choice[1]);
}

TEST(StereoFaceChooser, OneEyeAloneStillGivesThatEyesFace) {
  const auto choice = chooseStereoFaces(Candidates{List{kRealLeft}, List{}}, {std::nullopt, std::nullopt});
  ASSERT_TRUE(choice[0]);
  EXPECT_FALSE(choice[1]);
}

}  // namespace
}  // namespace vergence::vision
