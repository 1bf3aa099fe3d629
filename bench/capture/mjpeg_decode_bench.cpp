// MJPEG 640x480 to 8-bit grey (target: <= 0.5 ms median), timed per frame on
// UVC-style MJPEG (YCbCr 4:2:2, no Huffman tables) of the simulator's hard (and clean) scene, with
// the decoder the processing thread uses. A full colour decode is shown for comparison.
// Band decode (target: <= 0.25 ms median at q95): only the rows the pointer
// readout reads (capture::readout_rows: pointer rows and the tick rows it found in a
// first, full frame), as the daemon decodes every frame after a measurement's first.
//   bench_capture_mjpeg_decode [frames]   (default 3000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include <turbojpeg.h>

#include "bench_support.hpp"
#include "capture/grey_decoder.hpp"
#include "capture/mjpeg_encoder.hpp"
#include "codec/jpeg_band_decoder.hpp"
#include "codec/turbojpeg_handle.hpp"
#include "core/readout/pointer_readout.hpp"
#include "sim/measurement_simulator.hpp"
#include "sim/scene_params.hpp"

namespace {

// The rows the daemon's readout reads in the simulator's `scene`: its config as
// daemon/pipeline_settings.cpp maps the `sim` source, fed one full frame.
gyrod::codec::RowBands readout_band(const char* scene_name, const cv::Mat& first_frame) {
  gyrod::sim::SceneParams scene;
  gyrod::sim::apply_scene_preset(scene, scene_name);
  gyrod::core::readout::ReadoutConfig config;
  config.scale = {scene.scale.zero_px, scene.scale.px_per_incr, scene.scale.sign};
  config.pointer_rows = {scene.pointer_top_px, scene.pointer_bottom_px};
  config.polarity = scene.polarity == gyrod::sim::Polarity::bright_on_dark ? gyrod::core::readout::Polarity::bright
                                                                           : gyrod::core::readout::Polarity::dark;
  gyrod::core::readout::PointerReadout readout(config);
  gyrod::core::readout::PointerReading reading;
  readout.process(first_frame, reading);
  return gyrod::capture::readout_rows(readout, reading);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gyrod::capture;
  using Clock = std::chrono::steady_clock;
  const int count = argc > 1 ? std::atoi(argv[1]) : 3000;
  if (count < 10) {
    std::fprintf(stderr, "usage: bench_capture_mjpeg_decode [frames >= 10, default 3000]\n");
    return 2;
  }
  // The hard scene (ticks inside the pointer rows 150-239) as before, and the clean
  // scene at q95 (ticks 135-214 above the pointer rows 240-329, as bench_daemon_live_cpu
  // replays): the lower the band's last row, the more Huffman data before it.
  struct Run {
    const char* scene;
    int quality;
  };
  for (const Run run : {Run{"hard", 80}, Run{"hard", 95}, Run{"clean", 95}}) {
    const int quality = run.quality;
    const auto images = gyrod::capture::bench::simulator_frames(16, run.scene);
    MjpegEncoder encoder(quality, false);
    std::vector<std::vector<std::uint8_t>> jpegs;
    std::size_t bytes = 0;
    for (const auto& image : images) {
      const auto j = encoder.encode(image.data, image.cols, static_cast<int>(image.step[0]), image.rows);
      jpegs.emplace_back(j.begin(), j.end());
      bytes += j.size();
    }
    const FrameFormat format = packed_format(PixelFormat::mjpeg, 640, 480);
    GreyDecoder decoder;
    cv::Mat scratch;
    cv::Mat out;
    if (decoder.decode(format, jpegs.front(), scratch, out) != DecodeStatus::ok) {
      std::fprintf(stderr, "decode failed: %s\n", decoder.last_jpeg_error().c_str());
      return 1;
    }
    // Full and band decode (the readout's rows only, the rest marked, as Capture::pop
    // does it) take turns frame by frame, so that both see the same load; beside them,
    // libjpeg's part of the band (no marking of the other rows) and its fixed cost per
    // frame (header, tables, set-up: row 0 only).
    const gyrod::codec::RowBands band = readout_band(run.scene, out);
    gyrod::codec::RowBands first_row;
    first_row.add(0, 1);
    gyrod::codec::JpegBandDecoder libjpeg;
    cv::Mat band_scratch;
    cv::Mat band_out;
    cv::Mat libjpeg_out(480, 640, CV_8UC1);
    std::vector<double> grey_ms;
    std::vector<double> band_ms;
    std::vector<double> libjpeg_ms;
    std::vector<double> setup_ms;
    const auto timed = [](std::vector<double>& into, const auto& work) {
      const auto t0 = Clock::now();
      const bool ok = work();
      into.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      return ok;
    };
    for (int i = 0; i < count; ++i) {
      const auto& jpeg = jpegs[static_cast<std::size_t>(i) % jpegs.size()];
      const bool ok =
          timed(grey_ms, [&] { return decoder.decode(format, jpeg, scratch, out) == DecodeStatus::ok; }) &&
          timed(band_ms,
                [&] { return decoder.decode(format, jpeg, band_scratch, band_out, band) == DecodeStatus::ok; }) &&
          timed(libjpeg_ms,
                [&] {
                  return libjpeg.decode_grey(jpeg, 640, 480, band, libjpeg_out.data, libjpeg_out.step[0]) ==
                         gyrod::codec::BandDecodeStatus::ok;
                }) &&
          timed(setup_ms, [&] {
            return libjpeg.decode_grey(jpeg, 640, 480, first_row, libjpeg_out.data, libjpeg_out.step[0]) ==
                   gyrod::codec::BandDecodeStatus::ok;
          });
      if (!ok) {
        std::fprintf(stderr, "decode failed: %s\n", decoder.last_jpeg_error().c_str());
        return 1;
      }
    }
    // The band's rows must be the full decode's (checked here too, on the last frame).
    decoder.decode(format, jpegs[static_cast<std::size_t>(count - 1) % jpegs.size()], scratch, out);
    for (const auto& r : band.ranges()) {
      if (cv::norm(band_out.rowRange(r.begin, r.end), out.rowRange(r.begin, r.end), cv::NORM_INF) != 0.0) {
        std::fprintf(stderr, "band decode differs from the full decode in rows %d-%d\n", r.begin, r.end);
        return 1;
      }
    }
    // For comparison: the same frames decoded to BGR, as a generic decoder would.
    auto tj = gyrod::codec::make_jpeg_decompressor();
    std::vector<std::uint8_t> bgr(640 * 480 * 3);
    std::vector<double> colour_ms;
    for (int i = 0; i < count / 4; ++i) {
      const auto& jpeg = jpegs[static_cast<std::size_t>(i) % jpegs.size()];
      const auto t0 = Clock::now();
      tjDecompress2(tj.get(), jpeg.data(), static_cast<unsigned long>(jpeg.size()), bgr.data(), 640, 0, 480, TJPF_BGR,
                    0);
      colour_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    // The same frames to grey with libjpeg-turbo's fast integer IDCT (TJFLAG_FASTDCT):
    // the candidate speed-up, with how far its pixels stray from the accurate decode.
    cv::Mat fast(480, 640, CV_8UC1);
    std::vector<double> fast_ms;
    double fast_max_dn = 0.0;
    double fast_mean_abs_dn = 0.0;
    for (int i = 0; i < count; ++i) {
      const auto& jpeg = jpegs[static_cast<std::size_t>(i) % jpegs.size()];
      const auto t0 = Clock::now();
      const int r = tjDecompress2(tj.get(), jpeg.data(), static_cast<unsigned long>(jpeg.size()), fast.data, 640, 640,
                                  480, TJPF_GRAY, TJFLAG_STOPONWARNING | TJFLAG_FASTDCT);
      fast_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (r != 0) {
        std::fprintf(stderr, "fast decode failed: %s\n", tjGetErrorStr2(tj.get()));
        return 1;
      }
      if (i < static_cast<int>(jpegs.size())) {
        decoder.decode(format, jpeg, scratch, out);
        fast_max_dn = std::max(fast_max_dn, cv::norm(fast, out, cv::NORM_INF));
        fast_mean_abs_dn += cv::norm(fast, out, cv::NORM_L1) / (640.0 * 480.0) / static_cast<double>(jpegs.size());
      }
    }
    const double median = bench::quantile(grey_ms, 0.5);
    const double p99 = bench::quantile(grey_ms, 0.99);
    std::printf(
        "MJPEG 640x480 q%d, %s scene (%.0f kB/frame) -> grey: median %.3f ms, p99 %.3f ms over %d frames  "
        "target <= 0.5 ms median   (full colour decode: median %.3f ms)\n",
        quality, run.scene, static_cast<double>(bytes) / jpegs.size() / 1024.0, median, p99, count,
        bench::quantile(colour_ms, 0.5));
    std::printf(
        "    with TJFLAG_FASTDCT -> grey: median %.3f ms, p99 %.3f ms; differs from the accurate IDCT by "
        "max %.0f DN, mean |d| %.3f DN\n",
        bench::quantile(fast_ms, 0.5), bench::quantile(fast_ms, 0.99), fast_max_dn, fast_mean_abs_dn);
    char rows[96] = "";
    int at = 0;
    for (const auto& r : band.ranges()) {
      at += std::snprintf(rows + at, sizeof rows - static_cast<std::size_t>(at), "%s%d-%d", at > 0 ? ", " : "", r.begin,
                          r.end - 1);
    }
    const double band_median = bench::quantile(band_ms, 0.5);
    std::printf(
        "    band decode (readout rows %s: %d of 480) -> grey: median %.3f ms, p99 %.3f ms   "
        "full: median %.3f ms, p99 %.3f ms%s\n",
        rows, band.rows(), band_median, bench::quantile(band_ms, 0.99), median, p99,
        quality == 95 ? (band_median <= 0.25 ? "   target (issue 15) <= 0.25 ms median: met"
                                             : "   target (issue 15) <= 0.25 ms median: MISSED")
                      : "");
    std::printf(
        "      libjpeg's part (no marking of the other %d rows): median %.3f ms; its fixed cost per frame (header, "
        "tables: row 0 only): median %.3f ms\n",
        480 - band.rows(), bench::quantile(libjpeg_ms, 0.5), bench::quantile(setup_ms, 0.5));
  }
  return 0;
}
