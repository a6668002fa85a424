// Learning a camera's latency from the head's own moves: the vote over many moves' bounds,
// the whole-view shift it measures them with, and the learner on a synthetic camera whose
// latency it is not told.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "vergence/control/settle_model.hpp"
#include "vergence/geometry/joint_mapping.hpp"
#include "vergence/loop/latency_learner.hpp"
#include "vergence/loop/latency_vote.hpp"
#include "vergence/loop/view_shift.hpp"

namespace vergence::loop {
namespace {

TEST(LatencyVote, TheTopOfWhatTheMovesAgreeOnIsTheAnswer) {
  LatencyVote vote(15, 3, 0.75);
  vote.add({0.100, 0.133});
  vote.add({0.110, 0.143});
  EXPECT_FALSE(vote.consensus()) << "two moves are not enough";
  vote.add({0.120, 0.153});
  const auto c = vote.consensus();
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->latency_s, 0.133);  // the least of the highs: the overlap's top
  EXPECT_DOUBLE_EQ(c->low_s, 0.120);
  EXPECT_EQ(c->agreeing, 3u);
}

TEST(LatencyVote, AMoveThatDisagreesIsOutvotedAndTooManyLeaveNoAnswer) {
  LatencyVote vote(15, 3, 0.75);
  for (int i = 0; i < 4; ++i) vote.add({0.150 + 0.005 * i, 0.183 + 0.005 * i});
  vote.add({-0.001, 0.030});  // a face that moved by itself: "moved" a frame after the command
  auto c = vote.consensus();
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->latency_s, 0.183);
  EXPECT_EQ(c->agreeing, 4u);
  EXPECT_EQ(c->moves, 5u);
  // As many wrong as right: no answer rather than a guess.
  for (int i = 0; i < 3; ++i) vote.add({-0.001, 0.030});
  EXPECT_FALSE(vote.consensus());
}

// Moves at the same phase of the frame clock: one move's first moved frame is another's last
// still one, so a lone bound with no still frame ends where the others begin. It must not
// outvote them with a window of no width below the truth.
TEST(LatencyVote, ABoundEndingWhereTheOthersBeginDoesNotWin) {
  LatencyVote vote(15, 3, 0.75);
  // The same time reached through different sums: a rounding apart.
  for (int i = 0; i < 4; ++i) vote.add({0.0273 - 1e-12, 0.0607});
  vote.add({-1e9, 0.0273});
  const auto c = vote.consensus();
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->latency_s, 0.0607);
  EXPECT_NEAR(c->low_s, 0.0273, 1e-9);
  EXPECT_EQ(c->agreeing, 4u);
}

TEST(LatencyVote, OnlyTheNewestBoundsAreKept) {
  LatencyVote vote(4, 3, 0.75);
  for (int i = 0; i < 4; ++i) vote.add({0.050, 0.083});
  for (int i = 0; i < 4; ++i) vote.add({0.200, 0.233});  // the camera's path changed
  const auto c = vote.consensus();
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->latency_s, 0.233);
  EXPECT_EQ(vote.size(), 4u);
}

TEST(LatencyVote, NonsenseBoundsAreIgnored) {
  LatencyVote vote(15, 1, 0.5);
  vote.add({0.2, 0.1});
  vote.add({NAN, 0.1});
  vote.add({0.0, INFINITY});
  EXPECT_EQ(vote.size(), 0u);
  EXPECT_FALSE(vote.consensus());
}

// A room's texture seen through a 640x480 window whose content is shifted by (dx, dy).
cv::Mat view(const cv::Mat& room, cv::Point2d content_shift) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 200 + content_shift.x, 0, 1, 150 + content_shift.y);
  cv::Mat out;
  cv::warpAffine(room, out, m, {640, 480}, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
  return out;
}

cv::Mat roomTexture() {
  cv::Mat room(900, 1100, CV_8UC3);
  cv::RNG rng(7);
  room.setTo(cv::Scalar(120, 120, 120));
  for (int i = 0; i < 700; ++i) {
    const cv::Point p(rng.uniform(0, room.cols), rng.uniform(0, room.rows));
    cv::circle(room, p, rng.uniform(3, 40), cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), cv::FILLED);
  }
  cv::GaussianBlur(room, room, {0, 0}, 1.2);
  return room;
}

TEST(ViewShift, FindsTheWholeViewsShiftToAThirdOfAPixel) {
  const cv::Mat room = roomTexture();
  const ViewProfile before = viewProfile(view(room, {0, 0}));
  for (const cv::Point2d shift : {cv::Point2d(0, 0), cv::Point2d(-37.0, 0), cv::Point2d(12.4, -6.6),
                                  cv::Point2d(0.5, 0.0), cv::Point2d(-3.2, 21.7)}) {
    // WARP_INVERSE_MAP samples room(x + 200 + s): the content moves by -s in the view.
    const cv::Point2d found = profileShift(before, viewProfile(view(room, -shift)), 60);
    // A third of a pixel: the rows' means change a little as content enters at one side.
    EXPECT_NEAR(found.x, shift.x, 0.3) << shift;
    EXPECT_NEAR(found.y, shift.y, 0.3) << shift;
  }
}

// A camera on the left eye of a head whose true latency the learner is not told: frames every
// `period`, rendered at their exposure from where the horn really was (the motion model, plus a
// servo dead time the model does not know), stamped on arrival only.
struct SyntheticHead {
  double latency_s, period_s = 1.0 / 30, dead_time_s = 0.008, fx = 417;
  ServosConfig servos = defaultServos();
  control::SettleModel truth{servos, 0.0};
  control::SettleModel model{servos, 0.04};
  cv::Mat room = roomTexture();
  rig::JointPositions targets{5984, 5984, 5984, 5984};
  int frame = 0;

  explicit SyntheticHead(double latency) : latency_s(latency) {
    truth.reset(targets, -10);
    model.reset(targets, -10);
  }
  double leftViewDeg(double t) const {
    return geometry::positionToAngle(servos.joint(Joint::Pan), truth.positionAt(Joint::Pan, t)) +
           geometry::positionToAngle(servos.joint(Joint::Left), truth.positionAt(Joint::Left, t));
  }
  rig::StereoFrame next() {
    const double exposure = frame++ * period_s;
    // Turning right moves the content left (view() moves it by minus its argument).
    const double content_px = -fx * leftViewDeg(exposure - dead_time_s) * CV_PI / 180;
    rig::StereoFrame f;
    f.left.image = f.right.image = view(room, {-content_px, 0});
    f.left.arrival_s = f.right.arrival_s = exposure + latency_s;
    f.left.timestamp_s = f.right.timestamp_s = f.left.arrival_s;  // no latency applied yet
    f.left.timestamp_source = f.right.timestamp_source = rig::TimestampSource::Arrival;
    return f;
  }
  // Turns the left eye by `deg` at `time_s`: the truth and the model are told at once.
  void turnLeftEye(double deg, double time_s) {
    targets[static_cast<int>(Joint::Left)] +=
        static_cast<int>(std::lround(deg * servos.joint(Joint::Left).direction * 44.8));
    truth.commanded(targets, time_s);
    model.commanded(targets, time_s);
  }
};

// What the learner applied to the left camera (-1: nothing), and the learning behind it.
struct Learnt {
  double applied_s = -1;
  EyeLatencyLearning before;  // before the value was taken
  EyeLatencyLearning after;
};

Learnt learnLeft(double latency_s, int moves) {
  SyntheticHead head(latency_s);
  LatencyLearner learner;
  std::mt19937 rng(3);
  double last_arrival = 0;
  for (int move = 0; move < moves; ++move) {
    // Some frames at rest, then a move sent at a random moment after the newest frame arrived.
    for (int i = 0; i < 15; ++i) {
      const rig::StereoFrame f = head.next();
      learner.observe(f, {0, 0});
      last_arrival = f.left.arrival_s;
    }
    const double at = last_arrival + std::uniform_real_distribution<double>(0.001, 0.030)(rng);
    head.turnLeftEye(move % 2 ? -4.0 : 4.0, at);
    learner.commanded(at, head.model, head.servos, {head.fx, head.fx}, {true, false}, true);
  }
  for (int i = 0; i < 15; ++i) learner.observe(head.next(), {0, 0});
  Learnt learnt;
  learnt.before = learner.learning(0);
  const auto update = learner.takeUpdate(0);
  EXPECT_FALSE(learner.takeUpdate(1)) << "the right camera was not the learner's";
  learnt.applied_s = update.value_or(-1);
  learnt.after = learner.learning(0);
  return learnt;
}

double learnLeftLatency(double latency_s, int moves) { return learnLeft(latency_s, moves).applied_s; }

// The applied value is the top of what the moves allow; the window down to their bottom holds
// the truth (the latency and the dead time the model does not know), so a frame placed over it
// is placed where it was exposed.
TEST(LatencyLearner, TheWindowBelowTheAppliedValueHoldsTheTruth) {
  for (const double latency : {0.0, 0.050, 0.150}) {
    const Learnt learnt = learnLeft(latency, 12);
    EXPECT_FALSE(learnt.before.spreadS()) << "nothing applied yet";
    ASSERT_TRUE(learnt.after.spreadS()) << latency;
    const double spread = *learnt.after.spreadS();
    const double truth = latency + 0.008;
    EXPECT_GE(spread, 0) << latency;
    EXPECT_LE(spread, 1.0 / 30 + 0.002) << "a frame period at most: " << latency;
    EXPECT_LE(learnt.applied_s - spread, truth + 0.002) << latency;
    EXPECT_GE(learnt.applied_s, truth - 0.002) << latency;
  }
}

TEST(LatencyLearner, LearnsACameraLatencyFromTheHeadsMovesOnTheSafeSide) {
  for (const double latency : {0.0, 0.050, 0.150, 0.250}) {
    const double learnt = learnLeftLatency(latency, 12);
    // Never shorter than the truth (the dangerous side: a frame taken during a move would pass
    // for a still one), and within the dead time the model does not know plus a few ms.
    EXPECT_GE(learnt, latency) << latency;
    EXPECT_LE(learnt, latency + 0.008 + 0.012) << latency;
  }
}

TEST(LatencyLearner, NoAnswerFromTooFewMoves) {
  EXPECT_LT(learnLeftLatency(0.1, 2), 0);
}

TEST(LatencyLearner, AMoveTooSmallToSeeTeachesNothing) {
  SyntheticHead head(0.1);
  LatencyLearner learner;
  for (int move = 0; move < 8; ++move) {
    for (int i = 0; i < 20; ++i) learner.observe(head.next(), {0, 0});
    head.turnLeftEye(move % 2 ? -0.3 : 0.3, head.frame * head.period_s);  // 2 px
    learner.commanded(head.frame * head.period_s, head.model, head.servos, {head.fx, head.fx},
                      {true, true}, true);
  }
  EXPECT_EQ(learner.learning(0).moves, 0u);
}

}  // namespace
}  // namespace vergence::loop
