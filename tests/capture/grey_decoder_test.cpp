// Decoding to 8-bit grey: GREY views, YUYV luma, MJPEG luma (with and without Huffman
// tables), and corrupt input of every kind rejected without a crash. MJPEG band decode:
// the band's rows as a full decode has them, the rest marked, the same rejections, and
// the pointer readout's results identical to those from full decodes.
#include "capture/grey_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "capture/mjpeg_encoder.hpp"
#include "core/readout/pointer_readout.hpp"
#include "sim/measurement_simulator.hpp"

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

cv::Mat textured(int width, int height, std::uint32_t seed) {
  cv::Mat m = gradient(width, height);
  std::mt19937 rng(seed);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int v = m.at<std::uint8_t>(y, x) + static_cast<int>(rng() % 41) - 20;
      m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
  return m;
}

codec::RowBands bands(std::initializer_list<codec::RowRange> ranges) {
  codec::RowBands b;
  for (const auto& r : ranges) EXPECT_TRUE(b.add(r.begin, r.end));
  return b;
}

TEST(GreyDecoder, MjpegBandRowsAreTheFullDecodesRowsAndTheRestIsMarked) {
  const cv::Mat image = textured(640, 480, 7);
  const FrameFormat f = packed_format(PixelFormat::mjpeg, 640, 480);
  for (const int quality : {75, 95}) {
    for (const bool tables : {true, false}) {
      MjpegEncoder encoder(quality, tables);
      const auto jpeg = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
      const std::vector<std::uint8_t> bytes(jpeg.begin(), jpeg.end());
      GreyDecoder d;
      cv::Mat full_scratch;
      cv::Mat full;
      ASSERT_EQ(d.decode(f, bytes, full_scratch, full), DecodeStatus::ok);
      // Bands off the 8-row blocks, one at the very top, one reaching the last row.
      for (const auto& rows : {bands({{135, 215}, {240, 330}}), bands({{0, 3}, {101, 117}}), bands({{470, 480}}),
                               bands({{-20, 9}, {300, 900}})}) {
        cv::Mat scratch(480, 640, CV_8UC1, cv::Scalar(77));  // stale pixels from an earlier frame
        cv::Mat out;
        ASSERT_EQ(d.decode(f, bytes, scratch, out, rows), DecodeStatus::ok) << d.last_jpeg_error();
        ASSERT_EQ(out.data, scratch.data);
        int inside = 0;
        for (int y = 0; y < 480; ++y) {
          const bool in_band = rows.contains(y);
          inside += in_band ? 1 : 0;
          const cv::Mat expected = in_band ? full.row(y) : cv::Mat(1, 640, CV_8UC1, cv::Scalar(kOutsideBandDn));
          ASSERT_EQ(cv::norm(out.row(y), expected, cv::NORM_INF), 0.0)
              << "q" << quality << " row " << y << (in_band ? " (band)" : " (outside)");
        }
        EXPECT_GT(inside, 0);
        EXPECT_LT(inside, 480);
      }
      cv::Mat scratch;
      cv::Mat out;
      EXPECT_EQ(d.decode(packed_format(PixelFormat::mjpeg, 320, 240), bytes, scratch, out, bands({{10, 20}})),
                DecodeStatus::wrong_size);
    }
  }
}

TEST(GreyDecoder, MjpegBandDecodeRejectsCorruptJpegsAndRecovers) {
  const cv::Mat image = textured(160, 120, 3);
  MjpegEncoder encoder(90);
  const auto jpeg = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
  const std::vector<std::uint8_t> good(jpeg.begin(), jpeg.end());
  const FrameFormat f = packed_format(PixelFormat::mjpeg, 160, 120);
  const codec::RowBands rows = bands({{40, 60}, {100, 110}});
  GreyDecoder d;
  cv::Mat full_scratch;
  cv::Mat full;
  ASSERT_EQ(d.decode(f, good, full_scratch, full), DecodeStatus::ok);
  cv::Mat scratch;
  cv::Mat out;
  const auto decodes_as_before = [&] {
    if (d.decode(f, good, scratch, out, rows) != DecodeStatus::ok) return false;
    for (const auto& r : rows.ranges()) {
      if (cv::norm(out.rowRange(r.begin, r.end), full.rowRange(r.begin, r.end), cv::NORM_INF) != 0.0) return false;
    }
    return true;
  };
  ASSERT_TRUE(decodes_as_before());
  // Cut short before the band's end, with and without EOI; empty; noise: all rejected,
  // with libjpeg's reason, and the next good frame decodes as before.
  std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 3));
  EXPECT_EQ(d.decode(f, cut, scratch, out, rows), DecodeStatus::corrupt_jpeg);
  EXPECT_FALSE(d.last_jpeg_error().empty());
  EXPECT_TRUE(decodes_as_before());
  cut.push_back(0xFF);
  cut.push_back(0xD9);
  EXPECT_EQ(d.decode(f, cut, scratch, out, rows), DecodeStatus::corrupt_jpeg);
  EXPECT_TRUE(decodes_as_before());
  EXPECT_EQ(d.decode(f, std::span(good).first(0), scratch, out, rows), DecodeStatus::corrupt_jpeg);
  std::mt19937 rng(42);
  std::vector<std::uint8_t> noise(5000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  EXPECT_EQ(d.decode(f, noise, scratch, out, rows), DecodeStatus::corrupt_jpeg);
  EXPECT_TRUE(decodes_as_before());
  // A frame header of another size is that, not a crash.
  const cv::Mat small = textured(80, 64, 5);
  MjpegEncoder small_encoder(90);
  const auto other = small_encoder.encode(small.data, small.cols, static_cast<int>(small.step[0]), small.rows);
  EXPECT_EQ(d.decode(f, std::vector<std::uint8_t>(other.begin(), other.end()), scratch, out, rows),
            DecodeStatus::wrong_size);
  // Random damage: whatever the decoder says, no crash (ASan watches), and it recovers.
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> bad = good;
    const int hits = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < hits; ++i) bad[rng() % bad.size()] = static_cast<std::uint8_t>(rng());
    if (rng() % 4 == 0) bad.resize(rng() % bad.size());
    if (d.decode(f, bad, scratch, out, rows) != DecodeStatus::ok) ++rejected;
  }
  EXPECT_GT(rejected, 50);
  EXPECT_TRUE(decodes_as_before());
}

// Every field the readout fills, compared exactly (NaN equal to NaN).
void expect_same_reading(const core::readout::PointerReading& a, const core::readout::PointerReading& b, int frame) {
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_EQ(a.status, b.status) << "frame " << frame;
  EXPECT_EQ(a.mode, b.mode) << "frame " << frame;
  EXPECT_EQ(a.confidence_flags, b.confidence_flags) << "frame " << frame;
  EXPECT_EQ(a.ground, b.ground) << "frame " << frame;
  EXPECT_EQ(a.fit_columns, b.fit_columns) << "frame " << frame;
  EXPECT_EQ(a.masked_columns, b.masked_columns) << "frame " << frame;
  EXPECT_EQ(a.scale_mode, b.scale_mode) << "frame " << frame;
  EXPECT_EQ(a.camera_moved, b.camera_moved) << "frame " << frame;
  EXPECT_EQ(a.shift_compensated, b.shift_compensated) << "frame " << frame;
  const std::pair<double, double> numbers[] = {{a.position_px, b.position_px},
                                               {a.position_incr, b.position_incr},
                                               {a.sigma_px, b.sigma_px},
                                               {a.sigma_incr, b.sigma_incr},
                                               {a.match_score, b.match_score},
                                               {a.contrast_dn, b.contrast_dn},
                                               {a.width_px, b.width_px},
                                               {a.fit_rms_dn, b.fit_rms_dn},
                                               {a.noise_dn, b.noise_dn},
                                               {a.ground_dn, b.ground_dn},
                                               {a.candidate_px, b.candidate_px},
                                               {a.scale_sigma_incr, b.scale_sigma_incr},
                                               {a.camera_shift_px, b.camera_shift_px},
                                               {a.camera_shift_sigma_px, b.camera_shift_sigma_px}};
  for (std::size_t i = 0; i < std::size(numbers); ++i) {
    EXPECT_TRUE(same(numbers[i].first, numbers[i].second))
        << "frame " << frame << " field " << i << ": " << numbers[i].first << " vs " << numbers[i].second;
  }
}

struct BandCase {
  const char* name;
  core::readout::ScaleMode mode;
  bool shift;                           // linear mode: watch the ticks for the camera shift
  core::readout::PixelRange tick_rows;  // empty: found in the first frame
  bool expect_ticks;
};

// The simulator's gyro display as MJPEG q95 (a UVC camera's 4:2:2 without Huffman
// tables), read by two readouts: one from full decodes, one from band decodes as the
// daemon does them (the first frame whole, then readout_rows()). The band readout's
// frames get fresh noise outside the band every frame: a read there would show.
TEST(GreyDecoder, ReadoutGivesTheSameReadingsFromBandDecodesAsFromFullDecodes) {
  // The default scene: the ticks (rows 135-215) above the pointer rows (240-330), so
  // the band is two ranges and a read of the rows between or around them would show.
  sim::SimulationParams params;
  params.timing.duration_s = 5.0;
  const sim::SceneParams& scene = params.scene;
  ASSERT_LT(scene.tick_bottom_px, scene.pointer_top_px);
  const BandCase cases[] = {
      {"ticks mode, tick rows found", core::readout::ScaleMode::ticks, true, {}, true},
      {"ticks mode, tick rows configured",
       core::readout::ScaleMode::ticks,
       true,
       {scene.short_tick_top_px + 5, scene.tick_bottom_px - 5},
       true},
      {"linear, no shift monitor", core::readout::ScaleMode::linear, false, {}, false},
  };
  for (const BandCase& c : cases) {
    SCOPED_TRACE(c.name);
    core::readout::ReadoutConfig config;
    config.scale = {scene.scale.zero_px, scene.scale.px_per_incr, scene.scale.sign, c.mode};
    config.pointer_rows = {scene.pointer_top_px, scene.pointer_bottom_px};
    config.polarity = scene.polarity == sim::Polarity::bright_on_dark ? core::readout::Polarity::bright
                                                                      : core::readout::Polarity::dark;
    config.shift.enabled = c.shift;
    config.shift.tick_rows = c.tick_rows;
    core::readout::PointerReadout from_full(config);
    core::readout::PointerReadout from_band(config);
    core::readout::PointerReading full_reading;
    core::readout::PointerReading band_reading;
    sim::MeasurementSimulator simulator(params);
    MjpegEncoder encoder(95, false);
    GreyDecoder decoder;
    cv::Mat image;
    cv::Mat full_scratch;
    cv::Mat full;
    cv::Mat band_scratch;
    cv::Mat band;
    std::mt19937 rng(11);
    codec::RowBands rows;  // the first frame: whole
    int frames = 0;
    int ok = 0;
    int banded = 0;
    int shifts = 0;
    while (const auto frame = simulator.next()) {
      simulator.render(*frame, image);
      const auto jpeg = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
      const std::vector<std::uint8_t> bytes(jpeg.begin(), jpeg.end());
      const FrameFormat f = packed_format(PixelFormat::mjpeg, static_cast<std::uint32_t>(image.cols),
                                          static_cast<std::uint32_t>(image.rows));
      ASSERT_EQ(decoder.decode(f, bytes, full_scratch, full), DecodeStatus::ok);
      ASSERT_EQ(decoder.decode(f, bytes, band_scratch, band, rows), DecodeStatus::ok);
      if (!rows.empty()) {
        ++banded;
        EXPECT_EQ(rows.ranges().size(), c.expect_ticks ? 2U : 1U);
        EXPECT_LT(rows.rows(), band.rows);
        for (int y = 0; y < band.rows; ++y) {
          if (rows.contains(y)) continue;
          ASSERT_EQ(band.at<std::uint8_t>(y, 0), kOutsideBandDn);
          for (int x = 0; x < band.cols; ++x) band.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(rng());
        }
      }
      from_full.process(full, full_reading);
      from_band.process(band, band_reading);
      expect_same_reading(full_reading, band_reading, frames);
      ok += full_reading.ok() ? 1 : 0;
      shifts += std::isfinite(full_reading.camera_shift_px) ? 1 : 0;
      rows = readout_rows(from_band, band_reading);
      ++frames;
    }
    EXPECT_EQ(from_full.tick_rows().begin, from_band.tick_rows().begin);
    EXPECT_EQ(from_full.tick_rows().end, from_band.tick_rows().end);
    EXPECT_EQ(!from_band.tick_rows().empty(), c.expect_ticks);
    EXPECT_GT(frames, 100);
    EXPECT_EQ(banded, frames - 1);
    EXPECT_GT(ok, frames * 3 / 4) << "the readout read too few frames for the comparison to mean much";
    if (c.expect_ticks) {
      EXPECT_GT(shifts, frames / 2);
    }
  }
}

TEST(GreyDecoder, ReadoutRowsArePointerAndTickRowsOnceTheReadoutHasAFrame) {
  core::readout::ReadoutConfig config;
  config.pointer_rows = {240, 330};
  config.shift.tick_rows = {170, 210};
  core::readout::PointerReadout readout(config);
  core::readout::PointerReading reading;
  reading.status = core::readout::ReadoutStatus::wrong_size;
  EXPECT_TRUE(readout_rows(readout, reading).empty());
  const cv::Mat frame = textured(640, 480, 9);
  readout.process(frame, reading);
  ASSERT_NE(reading.status, core::readout::ReadoutStatus::wrong_size);
  const codec::RowBands rows = readout_rows(readout, reading);
  ASSERT_EQ(rows.ranges().size(), 2U);
  EXPECT_EQ(rows.ranges()[0], (codec::RowRange{170, 210}));
  EXPECT_EQ(rows.ranges()[1], (codec::RowRange{240, 330}));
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
