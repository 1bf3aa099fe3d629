// Image files read as grey frames: PNG/JPEG/PGM by content (not name) through codec/,
// anything else through the OpenCV media module; errors name the file.
#include "capture/grey_image_file.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "capture/media_module.hpp"
#include "capture_test_support.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

using testing::TempDir;

cv::Mat pattern() {
  cv::Mat grey(48, 64, CV_8UC1);
  cv::randu(grey, 0, 256);
  return grey;
}

std::string error_of(GreyImageFileReader& reader, const std::filesystem::path& path) {
  cv::Mat grey;
  try {
    reader.read(path, grey);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GreyImageFile, FormatsAreToldByContentAndOthersGoThroughTheMediaModule) {
  TempDir dir;
  const cv::Mat frame = pattern();
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", frame, png));
  std::ofstream(dir.path() / "really-a-png.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  ASSERT_TRUE(cv::imwrite((dir.path() / "frame.bmp").string(), frame));
  ASSERT_TRUE(cv::imwrite((dir.path() / "frame.tiff").string(), frame));
  GreyImageFileReader reader;
  for (const char* name : {"really-a-png.jpg", "frame.bmp", "frame.tiff"}) {
    cv::Mat grey;
    reader.read(dir.path() / name, grey);
    ASSERT_EQ(grey.type(), CV_8UC1) << name;
    EXPECT_EQ(cv::norm(grey, frame, cv::NORM_INF), 0.0) << name;  // all lossless
  }
}

TEST(GreyImageFile, WrittenFilesReadBackAndOpenCvReadsThem) {
  TempDir dir;
  const cv::Mat frame = pattern();
  GreyImageFileWriter writer;
  GreyImageFileReader reader;
  using image_sequence::ImageFormat;
  for (const ImageFormat format : {ImageFormat::png, ImageFormat::pgm, ImageFormat::jpeg}) {
    const auto path = dir.path() / std::to_string(static_cast<int>(format));
    writer.write(path, frame, format, 90);
    cv::Mat ours;
    reader.read(path, ours);
    const cv::Mat opencv = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
    EXPECT_LE(cv::norm(ours, opencv, cv::NORM_INF), 1.0) << path;
    if (format != ImageFormat::jpeg) {
      EXPECT_EQ(cv::norm(ours, frame, cv::NORM_INF), 0.0) << path;
    }
  }
  EXPECT_THROW(writer.write(dir.path() / "no-such-dir" / "x.png", frame, ImageFormat::png), SystemError);
}

TEST(GreyImageFile, BadFilesAreRefusedNamingTheFileAndTheProblem) {
  TempDir dir;
  GreyImageFileReader reader;
  const auto missing = dir.path() / "missing.png";
  EXPECT_NE(error_of(reader, missing).find(missing.string() + ": cannot open"), std::string::npos);
  std::ofstream(dir.path() / "empty.png").close();
  EXPECT_NE(error_of(reader, dir.path() / "empty.png").find("empty file"), std::string::npos);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", pattern(), png);
  png.resize(png.size() / 2);
  std::ofstream(dir.path() / "half.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const std::string half = error_of(reader, dir.path() / "half.png");
  EXPECT_NE(half.find("half.png: a damaged PNG"), std::string::npos) << half;
  std::ofstream(dir.path() / "notes.txt") << "not an image at all\n";
  const std::string text = error_of(reader, dir.path() / "notes.txt");
  EXPECT_NE(text.find("notes.txt: not PNG, JPEG or PGM"), std::string::npos) << text;
}

TEST(MediaModule, IsLookedForFirstWhereGyrodModuleDirSaysThenInTheBuildTree) {
  ::setenv("GYROD_MODULE_DIR", "/opt/elsewhere", 1);
  const auto candidates = media_module_candidates();
  ::unsetenv("GYROD_MODULE_DIR");
  ASSERT_GE(candidates.size(), 3U);  // this test runs from the build tree
  EXPECT_EQ(candidates.front(), "/opt/elsewhere");
  EXPECT_TRUE(std::filesystem::exists(candidates[1] / kMediaModuleFile)) << candidates[1];
  EXPECT_EQ(media_module_candidates().size(), candidates.size() - 1);
}

}  // namespace
}  // namespace gyrod::capture
