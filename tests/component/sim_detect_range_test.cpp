// The Haar cascade with the seed's settings on rendered frames: it finds the face straight
// ahead at every distance from 150 to 1500 mm at 640x480 with the eyes fixated on it, its box
// is centred on the placed point and about 150 mm wide, the full detectable range at 640x480
// and 320x240 is measured and printed, and the room alone now and then fools it.
#include "vergence/build_paths.hpp"
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <random>

#include "vergence/sim/error_profile.hpp"
#include "vergence/sim/scene_renderer.hpp"
#include "vergence/sim/sensor_effects.hpp"

namespace vergence::sim {
namespace {

const std::string kFace = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";
const geometry::HeadKinematics kHead(100);

// The seed's detector: haarcascade_frontalface_alt, scale 1.1, 2 neighbours, 20x20, Canny.
std::vector<cv::Rect> detectFaces(const cv::Mat& image) {
  static cv::CascadeClassifier cascade(std::string(VERGENCE_CASCADE_DIR) +
                                       "/haarcascade_frontalface_alt.xml");
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(grey, faces, 1.1, 2, cv::CASCADE_DO_CANNY_PRUNING, {20, 20});
  return faces;
}

SceneRenderer renderer(int width, int height) {
  const geometry::CameraModel camera = geometry::CameraModel::fromFov(width, height, 75);
  return SceneRenderer(Scene::room(1), FaceBillboard::astronautHead(kFace, 150), 100,
                       {camera, camera});
}

struct Sighting {
  cv::Point2d offset_px;  // box centre minus the target's projection
  double width_mm;        // box width at the target's distance
  double width_px;
};

// The box that contains the target's projection, if the cascade found one.
std::optional<Sighting> sight(const SceneRenderer& r, double z, geometry::Eye eye, double blur = 0,
                              double noise = 0) {
  const cv::Vec3d target(0, 0, z);
  const geometry::HeadAngles angles = *kHead.lookAt(target);
  cv::Mat image = r.render(angles, eye, target);
  SensorEffects(image.size(), blur, noise, 1).apply(image, static_cast<std::uint64_t>(z), 0);
  const cv::Point2d expected = *r.project(angles, eye, target);
  for (const cv::Rect& box : detectFaces(image)) {
    if (!cv::Rect2d(box).contains(expected)) continue;
    const cv::Point2d centre(box.x + box.width / 2.0, box.y + box.height / 2.0);
    const double distance = cv::norm(kHead.eyePose(angles, eye).toLocal(target));
    return Sighting{centre - expected, box.width * distance / r.camera(eye).fx(),
                    double(box.width)};
  }
  return std::nullopt;
}

TEST(SimDetectRange, FoundAtEveryDistanceFrom150To1500mmAt640x480) {
  const SceneRenderer r = renderer(640, 480);
  double width_sum = 0, offset_sum = 0;
  int n = 0;
  // Every 10 mm in the left eye; the right eye (the mirror image) every 50 mm, since each
  // full-frame cascade pass costs a few hundred milliseconds on a shared machine.
  for (int z = 150; z <= 1500; z += 10) {
    for (geometry::Eye eye : {geometry::Eye::Left, geometry::Eye::Right}) {
      if (eye == geometry::Eye::Right && z % 50 != 0) continue;
      const std::optional<Sighting> s = sight(r, z, eye);
      ASSERT_TRUE(s.has_value()) << "no face at " << z << " mm, eye " << static_cast<int>(eye);
      EXPECT_LT(cv::norm(s->offset_px), 0.12 * s->width_px) << "at " << z << " mm";
      EXPECT_GT(s->width_mm, 120) << "at " << z << " mm";
      EXPECT_LT(s->width_mm, 180) << "at " << z << " mm";
      width_sum += s->width_mm;
      offset_sum += cv::norm(s->offset_px) / s->width_px;
      ++n;
    }
  }
  const double mean_width = width_sum / n;
  EXPECT_NEAR(mean_width, 150, 7.5);  // the billboard is sized so the box is a face's width
  std::printf(
      "150-1500 mm at 640x480: %d sightings, mean box width %.1f mm, mean centre offset %.3f box "
      "widths\n",
      n, mean_width, offset_sum / n);
}

// The contiguous range around 600 mm in which the cascade finds the face (left eye, 5 % steps;
// the right eye sees the mirror image). With `near_too` false only the far end is searched.
std::pair<double, double> detectableRange(const SceneRenderer& r, double blur, double noise,
                                          bool near_too = true) {
  // A box on the target that is a face's size: very close, the cascade also fires on parts
  // of the face (an eye and the nose), which is not seeing the face.
  const auto found = [&](double z) {
    const std::optional<Sighting> s = sight(r, z, geometry::Eye::Left, blur, noise);
    return s && s->width_mm > 100 && s->width_mm < 225;
  };
  double near = 600, far = 600;
  while (near_too && near > 40 && found(near / 1.05)) near /= 1.05;
  while (far < 8000 && found(far * 1.05)) far *= 1.05;
  return {near, far};
}

TEST(SimDetectRange, FullRangeAt640x480And320x240) {
  const ErrorProfile seed_like = [] {
    Config config;
    config.servos = defaultServos();
    config.sim.profile = "seed-like";
    return ErrorProfile::fromConfig(config);
  }();
  std::vector<std::pair<double, double>> ideal, noisy;
  for (cv::Size size : {cv::Size(640, 480), cv::Size(320, 240)}) {
    const SceneRenderer r = renderer(size.width, size.height);
    ideal.push_back(detectableRange(r, 0, 0));
    noisy.push_back(detectableRange(r, seed_like.blur_sigma, seed_like.noise_sigma, false));
    std::printf(
        "detectable range at %dx%d (5 %% steps from 600 mm): ideal %.0f-%.0f mm, "
        "seed-like noise and blur up to %.0f mm\n",
        size.width, size.height, ideal.back().first, ideal.back().second, noisy.back().second);
  }
  EXPECT_LE(ideal[0].first, 150);
  EXPECT_GE(ideal[0].second, 1500);
  EXPECT_GE(noisy[0].second, 1500);
  // Half the resolution: the smallest face the cascade takes is twice as large in the scene.
  EXPECT_GE(ideal[1].second, 750);
  EXPECT_LT(ideal[1].second, 0.8 * ideal[0].second);
  EXPECT_LE(ideal[1].first, 150);
}

TEST(SimDetectRange, TheRoomAloneSometimesFoolsTheCascade) {
  const SceneRenderer r = renderer(640, 480);
  std::mt19937 rng(4);
  const auto uniform = [&](double low, double high) {
    return low + (high - low) * (static_cast<double>(rng()) / 4294967296.0);
  };
  constexpr int kViews = 60;
  int fooled = 0, false_faces = 0;
  for (int i = 0; i < kViews; ++i) {
    const geometry::HeadAngles angles{uniform(-45, 45), uniform(-30, 30), uniform(0, 5),
                                      uniform(0, 5)};
    // The face stands behind the head, out of every view: whatever is found is the room.
    const cv::Mat image = r.render(angles, geometry::Eye::Left, {0, 0, -1000});
    const std::size_t n = detectFaces(image).size();
    false_faces += static_cast<int>(n);
    fooled += n > 0 ? 1 : 0;
  }
  std::printf("room only: %d of %d random views have a false face (%d false faces)\n", fooled,
              kViews, false_faces);
  EXPECT_GE(fooled, 1);           // real rooms fool it now and then
  EXPECT_LE(fooled, kViews / 2);  // but not so often that tracking means nothing
}

TEST(SimDetectRange, AnAnchorMeasuredOnThePhotoAgreesWithTheCalibratedOne) {
  // What a custom sim.face_image gets (the cascade on the photo at a few scales) is close to
  // what the end-to-end calibration of the default photo found.
  const cv::Mat photo = cv::imread(kFace, cv::IMREAD_COLOR);
  const FaceBillboard::Anchor measured = FaceBillboard::measureAnchor(
      photo, std::string(VERGENCE_CASCADE_DIR) + "/haarcascade_frontalface_alt.xml");
  const FaceBillboard::Anchor stored = FaceBillboard::astronautHeadAnchor();
  EXPECT_LT(cv::norm(measured.centre - stored.centre), 1.5);
  EXPECT_NEAR(measured.box_width_px, stored.box_width_px, 0.05 * stored.box_width_px);
  const cv::Mat blank(100, 100, CV_8UC3, cv::Scalar::all(128));
  EXPECT_THROW(FaceBillboard::measureAnchor(
                   blank, std::string(VERGENCE_CASCADE_DIR) + "/haarcascade_frontalface_alt.xml"),
               std::runtime_error);
}

}  // namespace
}  // namespace vergence::sim
