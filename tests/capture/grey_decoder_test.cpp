// Decoding to 8-bit grey: GREY views, YUYV luma, MJPEG luma (with and without Huffman
// tables), and corrupt input of every kind rejected without a crash.
#include "capture/grey_decoder.hpp"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "capture/mjpeg_encoder.hpp"

namespace gyrod::capture {
namespace {

cv::Mat gradient(int width, int height) {
  cv::Mat m(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(40 + x / 4 + y / 3);
  }
  return m;
}

TEST(GreyDecoder, GreyIsAViewWithTheDriversStride) {
  GreyDecoder d;
  FrameFormat f = packed_format(PixelFormat::grey, 10, 4);
  f.bytes_per_line = 16;  // padded rows
  std::vector<std::uint8_t> bytes(16 * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
  cv::Mat scratch;
  cv::Mat out;
  ASSERT_EQ(d.decode(f, bytes, scratch, out), DecodeStatus::ok);
  EXPECT_EQ(out.data, bytes.data());
  EXPECT_EQ(out.step[0], 16U);
  EXPECT_EQ(out.cols, 10);
  EXPECT_EQ(out.at<std::uint8_t>(2, 3), 35);
  EXPECT_TRUE(scratch.empty());
  EXPECT_EQ(d.decode(f, std::span(bytes).first(16 * 3 + 9), scratch, out), DecodeStatus::too_small);
}

TEST(GreyDecoder, YuyvGivesTheLumaBytes) {
  GreyDecoder d;
  const FrameFormat f = packed_format(PixelFormat::yuyv, 8, 2);
  std::vector<std::uint8_t> bytes(32);
  for (int i = 0; i < 16; ++i) {
    bytes[static_cast<std::size_t>(2 * i)] = static_cast<std::uint8_t>(100 + i);
    bytes[static_cast<std::size_t>(2 * i + 1)] = static_cast<std::uint8_t>(i % 2 == 0 ? 50 : 200);  // chroma
  }
  cv::Mat scratch;
  cv::Mat out;
  ASSERT_EQ(d.decode(f, bytes, scratch, out), DecodeStatus::ok);
  EXPECT_EQ(out.data, scratch.data);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(out.at<std::uint8_t>(i / 8, i % 8), 100 + i);
  const auto* before = scratch.data;
  ASSERT_EQ(d.decode(f, bytes, scratch, out), DecodeStatus::ok);
  EXPECT_EQ(scratch.data, before);  // no allocation once the size is known
}

TEST(GreyDecoder, MjpegLumaMatchesTheEncodedImageWithAndWithoutHuffmanTables) {
  const cv::Mat image = gradient(640, 480);
  for (const bool tables : {true, false}) {
    MjpegEncoder encoder(95, tables);
    const auto jpeg = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
    const std::vector<std::uint8_t> bytes(jpeg.begin(), jpeg.end());
    bool has_dht = false;
    for (std::size_t i = 0; i + 1 < bytes.size(); ++i) has_dht = has_dht || (bytes[i] == 0xFF && bytes[i + 1] == 0xC4);
    EXPECT_EQ(has_dht, tables);
    GreyDecoder d;
    cv::Mat scratch;
    cv::Mat out;
    ASSERT_EQ(d.decode(packed_format(PixelFormat::mjpeg, 640, 480), bytes, scratch, out), DecodeStatus::ok);
    EXPECT_LT(cv::norm(out, image, cv::NORM_L1) / static_cast<double>(image.total()), 1.0);
    EXPECT_EQ(d.decode(packed_format(PixelFormat::mjpeg, 320, 240), bytes, scratch, out), DecodeStatus::wrong_size);
  }
}

TEST(GreyDecoder, CorruptJpegsAreRejectedNeverCrash) {
  const cv::Mat image = gradient(160, 120);
  MjpegEncoder encoder(90);
  const auto jpeg = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
  const std::vector<std::uint8_t> good(jpeg.begin(), jpeg.end());
  const FrameFormat f = packed_format(PixelFormat::mjpeg, 160, 120);
  GreyDecoder d;
  cv::Mat scratch;
  cv::Mat out;
  ASSERT_EQ(d.decode(f, good, scratch, out), DecodeStatus::ok);
  // Cut short (no EOI), cut short with EOI, empty: all rejected.
  EXPECT_NE(d.decode(f, std::span(good).first(good.size() / 2), scratch, out), DecodeStatus::ok);
  std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() * 2 / 3));
  cut.push_back(0xFF);
  cut.push_back(0xD9);
  EXPECT_EQ(d.decode(f, cut, scratch, out), DecodeStatus::corrupt_jpeg);
  EXPECT_FALSE(d.last_jpeg_error().empty());
  EXPECT_NE(d.decode(f, std::span(good).first(0), scratch, out), DecodeStatus::ok);
  // Random damage: whatever the decoder says, it must not crash (ASan watches).
  std::mt19937 rng(42);
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> bad = good;
    const int hits = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < hits; ++i) bad[rng() % bad.size()] = static_cast<std::uint8_t>(rng());
    if (rng() % 4 == 0) bad.resize(rng() % bad.size());
    if (d.decode(f, bad, scratch, out) != DecodeStatus::ok) ++rejected;
  }
  EXPECT_GT(rejected, 50);
  std::vector<std::uint8_t> noise(5000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  EXPECT_EQ(d.decode(f, noise, scratch, out), DecodeStatus::corrupt_jpeg);
}

TEST(MjpegEncoder, StripsHuffmanTablesOnlyFromWellFormedJpegs) {
  std::vector<std::uint8_t> out;
  const std::vector<std::uint8_t> not_jpeg = {1, 2, 3, 4, 5};
  EXPECT_FALSE(strip_huffman_tables(not_jpeg, out));
  const std::vector<std::uint8_t> broken = {0xFF, 0xD8, 0xFF, 0xC4, 0x00, 0x40, 1, 2};  // length past the end
  EXPECT_FALSE(strip_huffman_tables(broken, out));
}

}  // namespace
}  // namespace gyrod::capture
