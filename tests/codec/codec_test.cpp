// codec/: PNG, JPEG and PGM/PPM decoded to the grey OpenCV's imread(IMREAD_GRAYSCALE)
// gives for the same bytes (the reader gyrod used before), encoders round-tripping,
// damaged files refused with a reason, Exif orientation applied. JPEG band decode: the
// rows asked for as a full decode has them, for every sampling, other rows untouched.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "codec/exif_orientation.hpp"
#include "codec/image_kind.hpp"
#include "codec/jpeg_band_decoder.hpp"
#include "codec/jpeg_codec.hpp"
#include "codec/png_codec.hpp"
#include "codec/pnm_codec.hpp"
#include "codec/row_bands.hpp"
#include "core/error.hpp"

namespace gyrod::codec {
namespace {

// A frame with structure at every scale: gradients, a dark line, noise.
cv::Mat test_frame(int rows = 48, int cols = 64) {
  cv::Mat grey(rows, cols, CV_8UC1);
  cv::RNG rng(7);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const int v = 40 + 2 * x + y + (x == cols / 3 ? -35 : 0) + static_cast<int>(rng.uniform(-6, 7));
      grey.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  return grey;
}

cv::Mat test_colour_frame() {
  cv::Mat bgr(48, 64, CV_8UC3);
  cv::RNG rng(11);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(bgr, bgr, cv::Size(5, 5), 1.5);
  return bgr;
}

std::vector<std::uint8_t> encoded(const std::string& extension, const cv::Mat& image, std::vector<int> options = {}) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes, options));
  return bytes;
}

double max_difference(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  return cv::norm(a, b, cv::NORM_INF);
}

TEST(ImageKind, IsToldByTheFirstBytes) {
  const cv::Mat grey = test_frame();
  EXPECT_EQ(image_kind(encoded(".png", grey)), ImageKind::png);
  EXPECT_EQ(image_kind(encoded(".jpg", grey)), ImageKind::jpeg);
  EXPECT_EQ(image_kind(encoded(".pgm", grey)), ImageKind::pnm);
  EXPECT_EQ(image_kind(encoded(".bmp", grey)), ImageKind::other);
  EXPECT_EQ(image_kind({}), ImageKind::other);
}

TEST(Png, GreyColourAndSixteenBitFilesDecodeAsOpenCvReadsThem) {
  cv::Mat grey;
  cv::Mat scratch;
  const cv::Mat frame = test_frame();
  decode_png_grey(encoded(".png", frame), grey, scratch);
  EXPECT_EQ(max_difference(grey, frame), 0.0);  // lossless

  const cv::Mat colour = test_colour_frame();
  const auto colour_png = encoded(".png", colour);
  decode_png_grey(colour_png, grey, scratch);
  EXPECT_LE(max_difference(grey, cv::imdecode(colour_png, cv::IMREAD_GRAYSCALE)), 1.0);

  cv::Mat wide;
  frame.convertTo(wide, CV_16U, 257.0);  // 0..255 -> 0..65535
  decode_png_grey(encoded(".png", wide), grey, scratch);
  EXPECT_EQ(max_difference(grey, frame), 0.0);

  cv::Mat bgra;
  cv::cvtColor(colour, bgra, cv::COLOR_BGR2BGRA);  // opaque alpha: as if there were none
  decode_png_grey(encoded(".png", bgra), grey, scratch);
  EXPECT_LE(max_difference(grey, cv::imdecode(colour_png, cv::IMREAD_GRAYSCALE)), 1.0);
}

TEST(Png, EncodingRoundTripsAndDamageIsRefusedWithAReason) {
  const cv::Mat frame = test_frame(480, 640);
  std::vector<std::uint8_t> png;
  encode_png_grey(frame, png);
  EXPECT_EQ(max_difference(cv::imdecode(png, cv::IMREAD_UNCHANGED), frame), 0.0);  // OpenCV reads ours
  cv::Mat grey;
  cv::Mat scratch;
  png.resize(png.size() / 2);
  try {
    decode_png_grey(png, grey, scratch);
    ADD_FAILURE() << "half a PNG decoded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PNG"), std::string::npos) << e.what();
  }
  EXPECT_THROW(encode_png_grey(test_colour_frame(), png), InputError);
}

TEST(Jpeg, GreyAndColourFilesDecodeToTheLumaOpenCvReads) {
  JpegCodec codec;
  cv::Mat grey;
  for (const cv::Mat& image : {test_frame(), test_colour_frame()}) {
    const auto jpeg = encoded(".jpg", image, {cv::IMWRITE_JPEG_QUALITY, 90});
    codec.decode_grey(jpeg, grey);
    EXPECT_LE(max_difference(grey, cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE)), 1.0) << image.channels();
  }
}

TEST(Jpeg, EncodingMatchesOpenCvsEncoderAtTheSameQuality) {
  JpegCodec codec;
  const cv::Mat frame = test_frame(480, 640);
  for (const int quality : {50, 95}) {
    const auto ours = codec.encode_grey(frame, quality);
    const std::vector<std::uint8_t> copy(ours.begin(), ours.end());
    const cv::Mat reference =
        cv::imdecode(encoded(".jpg", frame, {cv::IMWRITE_JPEG_QUALITY, quality}), cv::IMREAD_GRAYSCALE);
    cv::Mat decoded;
    codec.decode_grey(copy, decoded);
    // The same quantisation tables and DCT: the same pixels, up to the DCT's rounding.
    EXPECT_LE(max_difference(decoded, reference), 1.0) << quality;
    EXPECT_GT(cv::norm(decoded, frame, cv::NORM_INF), 0.0) << "JPEG is lossy: the round trip must change pixels";
  }
  EXPECT_THROW((void)codec.encode_grey(frame, 0), InputError);
  EXPECT_THROW((void)codec.encode_grey(frame, 101), InputError);
}

TEST(Jpeg, ATruncatedFileIsRefusedNotHalfDecoded) {
  JpegCodec codec;
  auto jpeg = encoded(".jpg", test_frame(480, 640));
  jpeg.resize(jpeg.size() * 2 / 3);
  cv::Mat grey;
  EXPECT_THROW(codec.decode_grey(jpeg, grey), InputError);
  EXPECT_THROW(codec.decode_grey(std::vector<std::uint8_t>{0xFF, 0xD8, 0xFF}, grey), InputError);
}

// An APP1 Exif segment (little-endian TIFF, one IFD entry: Orientation) inserted after SOI.
std::vector<std::uint8_t> with_orientation(const std::vector<std::uint8_t>& jpeg, std::uint16_t orientation) {
  const std::vector<std::uint8_t> tiff{'I',
                                       'I',
                                       42,
                                       0,
                                       8,
                                       0,
                                       0,
                                       0,  // header, IFD0 at 8
                                       1,
                                       0,  // one entry
                                       0x12,
                                       0x01,
                                       3,
                                       0,
                                       1,
                                       0,
                                       0,
                                       0,  // Orientation SHORT x1
                                       static_cast<std::uint8_t>(orientation),
                                       0,
                                       0,
                                       0,  // value
                                       0,
                                       0,
                                       0,
                                       0};  // no next IFD
  std::vector<std::uint8_t> app1{0xFF, 0xE1, 0, 0, 'E', 'x', 'i', 'f', 0, 0};
  app1.insert(app1.end(), tiff.begin(), tiff.end());
  const std::size_t length = app1.size() - 2;
  app1[2] = static_cast<std::uint8_t>(length >> 8U);
  app1[3] = static_cast<std::uint8_t>(length & 0xFFU);
  std::vector<std::uint8_t> out(jpeg.size() + app1.size());  // SOI, APP1, the rest
  std::memcpy(out.data(), jpeg.data(), 2);
  std::memcpy(out.data() + 2, app1.data(), app1.size());
  std::memcpy(out.data() + 2 + app1.size(), jpeg.data() + 2, jpeg.size() - 2);
  return out;
}

TEST(Jpeg, ExifOrientationTurnsThePhotoUprightAsOpenCvDoes) {
  JpegCodec codec;
  const auto plain = encoded(".jpg", test_frame(48, 64), {cv::IMWRITE_JPEG_QUALITY, 95});
  EXPECT_EQ(exif_orientation(plain), 1);
  for (std::uint16_t orientation = 1; orientation <= 8; ++orientation) {
    const auto jpeg = with_orientation(plain, orientation);
    ASSERT_EQ(exif_orientation(jpeg), orientation);
    cv::Mat grey;
    codec.decode_grey(jpeg, grey);
    EXPECT_EQ(grey.rows, orientation >= 5 ? 64 : 48) << orientation;
    EXPECT_LE(max_difference(grey, cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE)), 1.0) << orientation;
  }
}

TEST(Pnm, BinaryAsciiWideAndColourMapsDecodeAsOpenCvReadsThem) {
  cv::Mat grey;
  cv::Mat scratch;
  const cv::Mat frame = test_frame();
  decode_pnm_grey(encoded(".pgm", frame), grey, scratch);
  EXPECT_EQ(max_difference(grey, frame), 0.0);
  const auto ascii = encoded(".pgm", frame, {cv::IMWRITE_PXM_BINARY, 0});
  ASSERT_EQ(ascii[1], '2');
  decode_pnm_grey(ascii, grey, scratch);
  EXPECT_EQ(max_difference(grey, frame), 0.0);
  cv::Mat wide;
  frame.convertTo(wide, CV_16U, 257.0);
  decode_pnm_grey(encoded(".pgm", wide), grey, scratch);
  EXPECT_EQ(max_difference(grey, frame), 0.0);
  const auto ppm = encoded(".ppm", test_colour_frame());
  decode_pnm_grey(ppm, grey, scratch);
  EXPECT_LE(max_difference(grey, cv::imdecode(ppm, cv::IMREAD_GRAYSCALE)), 1.0);

  const std::string commented = "P2\n# made by hand\n3 1 # width height\n10\n0 5 10\n";
  decode_pnm_grey({reinterpret_cast<const std::uint8_t*>(commented.data()), commented.size()}, grey, scratch);
  ASSERT_EQ(grey.cols, 3);
  EXPECT_EQ(grey.at<std::uint8_t>(0, 1), 128);  // 5 of 10, scaled to 255 and rounded
  EXPECT_EQ(grey.at<std::uint8_t>(0, 2), 255);
}

TEST(Pnm, DamagedHeadersAndRastersAreRefusedNamingTheProblem) {
  cv::Mat grey;
  cv::Mat scratch;
  const auto expect_refused = [&](const std::string& text, const std::string& says) {
    try {
      decode_pnm_grey({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, grey, scratch);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_refused("P5\n4 4\n255\nabc", "truncated");
  expect_refused("P5\nfour 4\n255\n", "width");
  expect_refused("P5\n4 4\n0\n", "maxval");
  expect_refused("P5\n0 4\n255\n", "size");
  expect_refused("P2\n2 1\n10\n3 11\n", "above maxval");
  std::vector<std::uint8_t> pgm;
  encode_pgm(test_frame(), pgm);
  EXPECT_EQ(max_difference(cv::imdecode(pgm, cv::IMREAD_UNCHANGED), test_frame()), 0.0);
}

// Hardening: a header decided how much memory a decoder took (a PGM of 65535 x 65535
// allocated 4 GiB before it found the raster missing). Now the size is checked first:
// against the hard cap, and against the frame size where it is known.
TEST(RowBands, RangesAreKeptSortedAndMergedWithinTheirCapacity) {
  RowBands b;
  EXPECT_TRUE(b.empty());
  EXPECT_TRUE(b.add(240, 330));
  EXPECT_TRUE(b.add(135, 215));
  EXPECT_TRUE(b.add(10, 10));  // empty: ignored
  ASSERT_EQ(b.ranges().size(), 2U);
  EXPECT_EQ(b.ranges()[0], (RowRange{135, 215}));
  EXPECT_EQ(b.ranges()[1], (RowRange{240, 330}));
  EXPECT_EQ(b.rows(), 80 + 90);
  EXPECT_TRUE(b.contains(135));
  EXPECT_FALSE(b.contains(215));
  EXPECT_TRUE(b.add(215, 240));  // touches both: one range
  ASSERT_EQ(b.ranges().size(), 1U);
  EXPECT_EQ(b.ranges()[0], (RowRange{135, 330}));
  RowBands full;
  for (int i = 0; i < RowBands::kMaxBands; ++i) EXPECT_TRUE(full.add(10 * i, 10 * i + 5));
  const RowBands before = full;
  EXPECT_FALSE(full.add(100, 105));  // a fifth range does not fit ...
  EXPECT_TRUE(full == before);       // ... and changes nothing
  EXPECT_TRUE(full.add(3, 22));      // merging three leaves room
  EXPECT_EQ(full.ranges().size(), 2U);
  const RowBands cut = b.clipped(200);
  ASSERT_EQ(cut.ranges().size(), 1U);
  EXPECT_EQ(cut.ranges()[0], (RowRange{135, 200}));
  EXPECT_TRUE(b.clipped(100).empty());
}

// Grey, 4:4:4, 4:2:2 and 4:2:0 (16-row blocks), baseline and progressive: every band row
// as JpegCodec's full decode has it, the rest of the buffer untouched.
TEST(JpegBand, BandRowsAreTheFullDecodesForEverySampling) {
  const cv::Mat grey = test_frame(120, 96);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  bgr += cv::Scalar(0, 20, 40);
  struct Case {
    const char* name;
    std::vector<std::uint8_t> bytes;
  };
  const auto colour = [&bgr](int subsampling, int flags) {
    auto tj = make_jpeg_compressor();
    unsigned char* out = nullptr;  // TurboJPEG's buffer, copied and freed below
    unsigned long size = 0;
    EXPECT_EQ(tjCompress2(tj.get(), bgr.data, bgr.cols, static_cast<int>(bgr.step[0]), bgr.rows, TJPF_BGR, &out, &size,
                          subsampling, 90, flags),
              0);
    std::vector<std::uint8_t> bytes(out, out + size);
    tjFree(out);
    return bytes;
  };
  const std::vector<Case> cases = {
      {"grey", encoded(".jpg", grey, {cv::IMWRITE_JPEG_QUALITY, 95})},
      {"4:4:4", colour(TJSAMP_444, 0)},
      {"4:2:2", colour(TJSAMP_422, 0)},
      {"4:2:0", colour(TJSAMP_420, 0)},
      {"4:2:0 progressive", colour(TJSAMP_420, TJFLAG_PROGRESSIVE)},
  };
  RowBands rows;
  ASSERT_TRUE(rows.add(5, 23));
  ASSERT_TRUE(rows.add(40, 41));
  ASSERT_TRUE(rows.add(97, 120));
  JpegBandDecoder band;
  JpegCodec codec;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    cv::Mat full;
    codec.decode_grey(c.bytes, full);
    cv::Mat out(120, 104, CV_8UC1, cv::Scalar(77));  // padded rows: stride 104
    ASSERT_EQ(band.decode_grey(c.bytes, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::ok)
        << band.last_error();
    for (int y = 0; y < 120; ++y) {
      const cv::Mat expected = rows.contains(y) ? full.row(y) : cv::Mat(1, 96, CV_8UC1, cv::Scalar(77));
      ASSERT_EQ(max_difference(out.row(y).colRange(0, 96), expected), 0.0) << "row " << y;
      ASSERT_EQ(max_difference(out.row(y).colRange(96, 104), cv::Mat(1, 8, CV_8UC1, cv::Scalar(77))), 0.0);
    }
    cv::Mat all(120, 96, CV_8UC1, cv::Scalar(0));
    ASSERT_EQ(band.decode_grey(c.bytes, 96, 120, RowBands{}, all.data, all.step[0]), BandDecodeStatus::ok);
    EXPECT_EQ(max_difference(all, full), 0.0);
    EXPECT_EQ(band.decode_grey(c.bytes, 96, 121, rows, out.data, out.step[0]), BandDecodeStatus::wrong_size);
  }
}

TEST(JpegBand, DamageIsAReasonNeverAThrowAndTheDecoderRecovers) {
  const cv::Mat grey = test_frame(120, 96);
  const std::vector<std::uint8_t> good = encoded(".jpg", grey);
  RowBands rows;
  ASSERT_TRUE(rows.add(60, 100));
  JpegBandDecoder band;
  cv::Mat out(120, 96, CV_8UC1);
  ASSERT_EQ(band.decode_grey(good, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::ok);
  const cv::Mat reference = out.clone();
  const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 2));
  EXPECT_EQ(band.decode_grey(cut, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::corrupt);
  EXPECT_NE(band.last_error().find("Premature end"), std::string_view::npos) << band.last_error();
  const std::vector<std::uint8_t> text = {'n', 'o', 't', ' ', 'a', ' ', 'J', 'P', 'E', 'G'};
  EXPECT_EQ(band.decode_grey(text, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::corrupt);
  EXPECT_FALSE(band.last_error().empty());
  EXPECT_EQ(band.decode_grey({}, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::corrupt);
  out.setTo(0);
  ASSERT_EQ(band.decode_grey(good, 96, 120, rows, out.data, out.step[0]), BandDecodeStatus::ok);
  EXPECT_EQ(max_difference(out.rowRange(60, 100), reference.rowRange(60, 100)), 0.0);
  EXPECT_TRUE(band.last_error().empty());
}

TEST(ImageLimits, SizesAreCheckedBeforeDecoding) {
  cv::Mat grey;
  cv::Mat scratch;
  const auto refusal = [](const auto& decode) -> std::string {
    try {
      decode();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string pgm = "P5\n65535 65535\n255\n\x01\x02";
  const std::span<const std::uint8_t> pgm_bytes(reinterpret_cast<const std::uint8_t*>(pgm.data()), pgm.size());
  EXPECT_NE(refusal([&] { decode_pnm_grey(pgm_bytes, grey, scratch); }).find("larger than gyrod reads"),
            std::string::npos);
  EXPECT_TRUE(scratch.empty()) << "memory was taken for it";
  const std::string small = "P5\n100 100\n255\n\x01";
  EXPECT_NE(refusal([&] {
              decode_pnm_grey({reinterpret_cast<const std::uint8_t*>(small.data()), small.size()}, grey, scratch);
            }).find("truncated"),
            std::string::npos);
  EXPECT_TRUE(scratch.empty()) << "memory was taken for a raster that is not there";

  const cv::Mat frame = test_frame();  // 64 x 48
  const ImageLimits other{32, 24};
  EXPECT_NE(refusal([&] {
              decode_png_grey(encoded(".png", frame), grey, scratch, other);
            }).find("an image of 64x48 pixels where the frames are 32x24"),
            std::string::npos);
  JpegCodec jpeg;
  EXPECT_NE(refusal([&] { jpeg.decode_grey(encoded(".jpg", frame), grey, other); }).find("64x48"), std::string::npos);
  // The expected size passes, the cap does not come near a camera frame.
  EXPECT_EQ(refusal([&] { decode_png_grey(encoded(".png", frame), grey, scratch, ImageLimits{64, 48}); }), "");
  EXPECT_NO_THROW(check_image_size(8192, 2048, {}));
  EXPECT_THROW(check_image_size(8193, 10, {}), InputError);
  EXPECT_THROW(check_image_size(6000, 6000, {}), InputError);  // 36 megapixels
}

}  // namespace
}  // namespace gyrod::codec
