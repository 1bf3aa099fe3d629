// gyroctl calibrate-scale [IMAGE | --live] [--sign ±1] [--zero-hint PX]: proposes the
// [scale] config from one frame (core/readout/scale_calibration.hpp).
#include <iostream>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "core/readout/scale_calibration.hpp"
#include "tools/gyroctl/command_support.hpp"
#include "tools/gyroctl/frame_image.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/scale_report.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct CalibrateOptions {
  std::string socket;
  std::string image;
  bool live = false;
  int sign = 1;
  std::optional<double> zero_hint_px;
  std::string polarity = "dark";
  bool json = false;
};

int run_calibrate(const CalibrateOptions& o) {
  if (o.live == !o.image.empty()) {
    throw InputError("give either IMAGE (a PNG/JPEG/PGM, an image-sequence directory or a .gyrodrec) or --live");
  }
  LoadedFrame frame;
  if (o.live) {
    GyrodClient client(resolve_socket_path(o.socket));
    const nlohmann::json snapshot = client.request({{"class", "SNAPSHOT"}}, "SNAPSHOT", std::chrono::seconds(15));
    const std::string path = snapshot.value("path", "");
    try {
      frame = load_first_frame(path);
    } catch (const InputError& e) {
      throw SystemError("gyrod wrote its frame to " + path +
                            " but it cannot be read here (run gyroctl on gyrod's machine, as a member of the group "
                            "owning gyrod's state directory): " +
                            e.what(),
                        EACCES);
    }
    frame.description = "gyrod's frame " + std::to_string(snapshot.value("seq", 0)) + " (" + path + ")";
  } else {
    frame = load_first_frame(o.image);
  }
  core::readout::ScaleCalibrationOptions options;
  options.sign = o.sign;
  options.zero_hint_px = o.zero_hint_px;
  options.polarity = o.polarity == "bright" ? core::readout::Polarity::bright : core::readout::Polarity::dark;
  const core::readout::ScaleCalibration cal = core::readout::calibrate_scale(frame.grey, options);
  if (o.json) {
    std::cout << scale_report_json(cal, frame.description).dump(2) << '\n';
  } else {
    std::cout << scale_report(cal, frame.description, frame.grey.cols, frame.grey.rows);
  }
  return 0;
}

}  // namespace

void add_calibrate_scale_command(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cal = app.add_subcommand(
      "calibrate-scale",
      "Propose the [scale] config (zero_px, px_per_incr, sign) from one frame of the gyro display: finds the tick\n"
      "rows and every tick, fits x = zero_px + px_per_incr * k robustly, finds zero from the labels (or --zero-hint)\n"
      "and prints the section to paste into /etc/gyrod/gyrod.toml, each tick's residual and what to check. The\n"
      "direction (sign) cannot be seen in the image: the labels read |k| on both sides of zero; give it with --sign.");
  cal->add_option("IMAGE", o->image,
                  "A frame: PNG, JPEG or PGM file, an image-sequence directory or a .gyrodrec recording (first frame)");
  cal->add_flag("--live", o->live, "Use gyrod's current frame (gyrod writes it to its state directory)");
  cal->add_option("--sign", o->sign, "1: scale numbers grow to the right in the image; -1: to the left")
      ->check(CLI::IsMember({-1, 1}))
      ->capture_default_str();
  cal->add_option("--zero-hint", o->zero_hint_px,
                  "Approximate image column of scale zero, px (snapped to a long tick)");
  cal->add_option("--polarity", o->polarity, "dark (ticks darker than the scale) or bright")
      ->check(CLI::IsMember({"dark", "bright"}))
      ->capture_default_str();
  add_socket_option(cal, o->socket);
  cal->add_flag("--json", o->json, "Print the proposal, every tick and the notes as JSON");
  cal->footer(
      "Examples:\n"
      "  gyroctl calibrate-scale --live\n"
      "  gyroctl calibrate-scale frame.png --sign -1\n"
      "  gyroctl calibrate-scale /var/lib/gyrod/recordings/mount-check.gyrodrec --zero-hint 330\n"
      "  gyroctl calibrate-scale /data/session3        # an image-sequence directory\n"
      "Exit status: 0 proposed, 1 gyrod cannot be reached, 2 the frame cannot be read or shows no tick comb.");
  cal->callback([o] { exit_with(guarded("calibrate-scale", [&] { return run_calibrate(*o); })); });
}

}  // namespace gyrod::tools::gyroctl
