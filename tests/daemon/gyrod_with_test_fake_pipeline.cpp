// TEST ONLY: gyrod with the test fake pipeline ($GYROD_FAKE options) and, if
// $GYROD_FAKE_LEDS names a file, LEDs that append their levels to it. The daemon's
// end-to-end tests run this as a real process; it is never installed.
#include <array>
#include <cstdio>
#include <cstdlib>

#include <fcntl.h>
#include <unistd.h>

#include "daemon/gyrod_main.hpp"
#include "daemon/unique_fd.hpp"
#include "tests/daemon/test_fake_pipeline.hpp"

namespace {

using namespace gyrod::daemon;

// "heartbeat=0 pointer=1 converged=0 fault=0" per change, one write per line.
class FileLedBackend final : public LedBackend {
 public:
  explicit FileLedBackend(const char* path) : fd_(::open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)) {}
  void set(Led led, bool lit) override {
    levels_[static_cast<std::size_t>(led)] = lit;
    char line[96];
    const int n = std::snprintf(line, sizeof line, "heartbeat=%d pointer=%d converged=%d fault=%d\n", levels_[0],
                                levels_[1], levels_[2], levels_[3]);
    if (fd_.valid() && n > 0) {
      [[maybe_unused]] const ssize_t written = ::write(fd_.get(), line, static_cast<std::size_t>(n));
    }
  }

 private:
  UniqueFd fd_;
  std::array<int, kLedCount> levels_{};
};

}  // namespace

int main(int argc, char** argv) {
  const char* fake = std::getenv("GYROD_FAKE");
  const std::string options = fake != nullptr ? fake : "";
  GyrodHooks hooks;
  hooks.make_pipeline = [options](const gyrod::config::Config& config) {
    return std::make_unique<testing::TestFakePipeline>(config, testing::FakePipelineOptions::parse(options));
  };
  if (const char* leds = std::getenv("GYROD_FAKE_LEDS")) {
    const std::string path = leds;
    hooks.make_leds = [path](const gyrod::config::LedConfig&) {
      return std::make_unique<FileLedBackend>(path.c_str());
    };
  }
  return gyrod_main(argc, argv, hooks);
}
