// Stills read with libpng and TurboJPEG agree with OpenCV's own codecs; bad files are refused
// naming the file.
#include "vergence/rig/image_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vergence/build_paths.hpp"

namespace vergence::rig {
namespace {

const std::string kFace = std::string(VERGENCE_TEST_DATA_DIR) + "/astronaut-head.png";

std::string tempFile(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const auto path = std::filesystem::temp_directory_path() / ("vergence-image-file-" + name);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return path.string();
}

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string errorOf(const std::string& path) {
  try {
    readImageFile(path);
  } catch (const ImageFileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ImageFile, PngMatchesOpenCvPixelForPixel) {
  const cv::Mat ours = readImageFile(kFace);
  const cv::Mat theirs = cv::imread(kFace, cv::IMREAD_COLOR);
  ASSERT_EQ(ours.type(), CV_8UC3);
  ASSERT_EQ(ours.size(), cv::Size(186, 225));
  EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0);
}

TEST(ImageFile, GreyPngAndJpegBecomeBgr) {
  const cv::Mat colour = cv::imread(kFace, cv::IMREAD_COLOR);
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  std::vector<std::uint8_t> png, jpeg;
  ASSERT_TRUE(cv::imencode(".png", grey, png));
  ASSERT_TRUE(cv::imencode(".jpg", colour, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const cv::Mat grey_read = readImageFile(tempFile("grey.png", png));
  ASSERT_EQ(grey_read.type(), CV_8UC3);
  cv::Mat channels[3];
  cv::split(grey_read, channels);
  for (const cv::Mat& c : channels) EXPECT_EQ(cv::norm(c, grey, cv::NORM_INF), 0);
  // Both decoders are libjpeg-turbo underneath; allow the last bit of IDCT rounding.
  const cv::Mat jpeg_read = readImageFile(tempFile("colour.jpg", jpeg));
  EXPECT_LE(cv::norm(jpeg_read, cv::imdecode(jpeg, cv::IMREAD_COLOR), cv::NORM_INF), 2);
  EXPECT_GT(cv::norm(jpeg_read, cv::NORM_L1), 0);
}

TEST(ImageFile, BadFilesAreRefusedNamingTheFile) {
  const std::string missing = "/nonexistent/face.png";
  EXPECT_NE(errorOf(missing).find(missing + ": cannot be read"), std::string::npos);

  const std::string text = tempFile("text.png", {'h', 'e', 'l', 'l', 'o'});
  EXPECT_NE(errorOf(text).find(text + ": neither PNG nor JPEG"), std::string::npos)
      << errorOf(text);

  std::vector<std::uint8_t> png = fileBytes(kFace);
  png.resize(png.size() / 2);
  const std::string half_png = tempFile("half.png", png);
  EXPECT_NE(errorOf(half_png).find(half_png + ": PNG decoding failed"), std::string::npos)
      << errorOf(half_png);

  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::imread(kFace), jpeg));
  jpeg.resize(jpeg.size() / 2);
  const std::string half_jpeg = tempFile("half.jpg", jpeg);
  EXPECT_NE(errorOf(half_jpeg).find(half_jpeg + ": JPEG decoding failed"), std::string::npos)
      << errorOf(half_jpeg);
}

}  // namespace
}  // namespace vergence::rig
