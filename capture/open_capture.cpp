#include "capture/open_capture.hpp"

#include <filesystem>

#include "capture/first_camera.hpp"
#include "capture/image_sequence_format.hpp"
#include "capture/image_sequence_source.hpp"
#include "capture/kernel_device_io.hpp"
#include "capture/recording_reader.hpp"
#include "capture/recording_source.hpp"
#include "capture/simulator_source.hpp"
#include "capture/v4l2ctl_hdr_source.hpp"
#include "capture/video_file_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad_source(std::string_view text, const char* why) {
  throw InputError("[source] '" + std::string(text) + "': " + why +
                   "; use v4l2:auto (the first camera), v4l2:/dev/video0, /dev/v4l/by-id/<camera>, replay:PATH "
                   "(recording, image-sequence "
                   "directory or video file) or sim");
}

}  // namespace

SourceSpec parse_source(std::string_view text) {
  SourceSpec spec;
  if (text == "sim") return spec;
  if (text.rfind("v4l2:", 0) == 0) {
    spec.kind = SourceSpec::Kind::v4l2;
    spec.path = std::string(text.substr(5));
    if (spec.path == kFirstCamera) return spec;
    if (spec.path.empty() || spec.path.front() != '/') {
      bad_source(text, "a camera is an absolute device path or \"auto\"");
    }
    return spec;
  }
  if (text.rfind("/dev/", 0) == 0) {
    spec.kind = SourceSpec::Kind::v4l2;
    spec.path = std::string(text);
    return spec;
  }
  if (text.rfind("replay:", 0) == 0) {
    spec.kind = SourceSpec::Kind::replay;
    spec.path = std::string(text.substr(7));
    if (spec.path.empty()) bad_source(text, "replay: needs a path");
    return spec;
  }
  bad_source(text, "not a source gyrod knows");
}

std::unique_ptr<FrameSource> open_replay_source(const std::string& path, const CaptureOptions& options) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw InputError("replay:" + path + ": no such file or directory");
  }
  if (fs::is_directory(status)) {
    if (!fs::exists(fs::path(path) / image_sequence::kFramesFile)) {
      throw InputError("replay:" + path + ": a directory to replay must hold a frames.csv (docs/image-sequence.md)");
    }
    return std::make_unique<ImageSequenceSource>(path, options.log);
  }
  if (recording::Reader::is_recording(path)) return std::make_unique<RecordingSource>(path, options.log);
  if (V4l2CtlHdrSource::is_hdr_file(path)) {
    HdrFileFormat hint;
    hint.pixel_format = options.camera.format;
    hint.width_px = options.camera.width_px;
    hint.height_px = options.camera.height_px;
    hint.fps = options.camera.fps;
    return std::make_unique<V4l2CtlHdrSource>(path, hint);
  }
  return std::make_unique<VideoFileSource>(path);
}

std::unique_ptr<Capture> open_capture(std::string_view source, const CaptureOptions& options) {
  const SourceSpec spec = parse_source(source);
  validate(options.camera);
  CaptureSettings settings;
  settings.source = std::string(source);
  settings.camera = options.camera;
  settings.tuning = options.tuning;
  settings.log = options.log;
  settings.on_state = options.on_state;
  if (spec.kind == SourceSpec::Kind::v4l2) {
    settings.device_path = spec.path == kFirstCamera ? first_camera_path() : spec.path;
    if (spec.path == kFirstCamera) {
      logf(options.log, LogLevel::info, "v4l2:auto: the first camera is %s", settings.device_path.c_str());
    }
    settings.overflow = options.overflow.value_or(OverflowPolicy::drop_newest);
    return std::make_unique<Capture>(std::make_unique<KernelDeviceIo>(), std::move(settings));
  }
  std::unique_ptr<FrameSource> frames = spec.kind == SourceSpec::Kind::sim
                                            ? std::make_unique<SimulatorSource>(options.simulation)
                                            : open_replay_source(spec.path, options);
  FakeDeviceConfig fake;
  // Named after the source, not "/dev/video0": every log line says where frames come from.
  fake.path = spec.kind == SourceSpec::Kind::sim ? std::string("sim") : "replay:" + spec.path;
  fake.pacing = options.pacing;
  fake.faults = options.faults;
  fake.formats = options.fake_formats;
  fake.timestamps = options.fake_timestamps;
  auto device = std::make_unique<FakeV4l2Device>(std::move(frames), std::move(fake), options.log);
  settings.device_path = device->config().path;
  // The frames are what they are: a replay keeps its own format and size; asking for
  // another one only makes sense together with fake_formats (tests of the decoders).
  if (options.fake_formats.empty()) settings.camera.format.reset();
  settings.keep_sequence_numbers = spec.kind == SourceSpec::Kind::replay;  // numbers as recorded
  settings.camera.width_px = 0;
  settings.camera.height_px = 0;
  settings.camera.fps = 0.0;
  settings.overflow = options.overflow.value_or(options.pacing.mode == Pacing::Mode::max ? OverflowPolicy::block
                                                                                         : OverflowPolicy::drop_newest);
  return std::make_unique<Capture>(std::move(device), std::move(settings));
}

}  // namespace gyrod::capture
