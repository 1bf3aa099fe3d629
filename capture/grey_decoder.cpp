#include "capture/grey_decoder.hpp"

#include <cstring>

#include <opencv2/core.hpp>

#include "core/readout/pointer_readout.hpp"

namespace gyrod::capture {

std::string_view to_string(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::ok:
      return "ok";
    case DecodeStatus::too_small:
      return "payload too small for the format";
    case DecodeStatus::corrupt_jpeg:
      return "corrupt JPEG";
    case DecodeStatus::wrong_size:
      return "JPEG size differs from the negotiated format";
  }
  return "?";
}

GreyDecoder::GreyDecoder() : jpeg_(codec::make_jpeg_decompressor()) {
  last_jpeg_error_.reserve(256);
}

DecodeStatus GreyDecoder::decode(const FrameFormat& format, std::span<const std::uint8_t> bytes, cv::Mat& scratch,
                                 cv::Mat& out, const codec::RowBands& rows) {
  const int width = static_cast<int>(format.width_px);
  const int height = static_cast<int>(format.height_px);
  auto* data = const_cast<std::uint8_t*>(bytes.data());  // cv::Mat has no const view; never written through
  switch (format.pixel_format) {
    case PixelFormat::grey:
    case PixelFormat::yuyv: {
      const std::size_t bpp = bytes_per_pixel(format.pixel_format);
      if (height <= 0 || format.bytes_per_line < format.width_px * bpp ||
          bytes.size() < static_cast<std::size_t>(format.bytes_per_line) * static_cast<std::size_t>(height - 1) +
                             static_cast<std::size_t>(width) * bpp) {
        return DecodeStatus::too_small;
      }
      if (format.pixel_format == PixelFormat::grey) {
        out = cv::Mat(height, width, CV_8UC1, data, format.bytes_per_line);
        return DecodeStatus::ok;
      }
      scratch.create(height, width, CV_8UC1);
      cv::extractChannel(cv::Mat(height, width, CV_8UC2, data, format.bytes_per_line), scratch, 0);
      out = scratch;
      return DecodeStatus::ok;
    }
    case PixelFormat::mjpeg: {
      if (!rows.empty() && rows.clipped(height).rows() < height) {
        const DecodeStatus status = decode_band(bytes, width, height, rows, scratch);
        if (status == DecodeStatus::ok) out = scratch;
        return status;
      }
      int w = 0;
      int h = 0;
      int subsampling = 0;
      int colorspace = 0;
      if (tjDecompressHeader3(jpeg_.get(), bytes.data(), static_cast<unsigned long>(bytes.size()), &w, &h, &subsampling,
                              &colorspace) != 0) {
        last_jpeg_error_ = tjGetErrorStr2(jpeg_.get());
        return DecodeStatus::corrupt_jpeg;
      }
      if (w != width || h != height) return DecodeStatus::wrong_size;
      scratch.create(height, width, CV_8UC1);
      if (tjDecompress2(jpeg_.get(), bytes.data(), static_cast<unsigned long>(bytes.size()), scratch.data, width,
                        static_cast<int>(scratch.step[0]), height, TJPF_GRAY, TJFLAG_STOPONWARNING) != 0) {
        last_jpeg_error_ = tjGetErrorStr2(jpeg_.get());
        return DecodeStatus::corrupt_jpeg;
      }
      out = scratch;
      return DecodeStatus::ok;
    }
  }
  return DecodeStatus::too_small;
}

DecodeStatus GreyDecoder::decode_band(std::span<const std::uint8_t> bytes, int width, int height,
                                      const codec::RowBands& rows, cv::Mat& scratch) {
  if (width <= 0 || height <= 0) return DecodeStatus::wrong_size;
  scratch.create(height, width, CV_8UC1);
  const codec::RowBands band = rows.clipped(height);
  switch (band_.decode_grey(bytes, width, height, band, scratch.data, scratch.step[0])) {
    case codec::BandDecodeStatus::ok:
      break;
    case codec::BandDecodeStatus::wrong_size:
      return DecodeStatus::wrong_size;
    case codec::BandDecodeStatus::corrupt:
      last_jpeg_error_.assign(band_.last_error());
      return DecodeStatus::corrupt_jpeg;
  }
  // Everything outside the band is marked, never left from an earlier frame.
  int y = 0;
  const auto mark = [&](int end) {
    if (end > y) std::memset(scratch.ptr(y), kOutsideBandDn, scratch.step[0] * static_cast<std::size_t>(end - y));
  };
  for (const codec::RowRange& r : band.ranges()) {
    mark(r.begin);
    y = r.end;
  }
  mark(height);
  return DecodeStatus::ok;
}

codec::RowBands readout_rows(const core::readout::PointerReadout& readout, const core::readout::PointerReading& last) {
  using core::readout::ReadoutStatus;
  codec::RowBands rows;
  if (last.status == ReadoutStatus::empty_frame || last.status == ReadoutStatus::wrong_type ||
      last.status == ReadoutStatus::wrong_size) {
    return rows;
  }
  const core::readout::PixelRange pointer = readout.config().pointer_rows;
  const core::readout::PixelRange ticks = readout.tick_rows();
  rows.add(pointer.begin, pointer.end);
  if (!ticks.empty() && !rows.add(ticks.begin, ticks.end)) rows.clear();  // two ranges always fit
  return rows;
}

}  // namespace gyrod::capture
