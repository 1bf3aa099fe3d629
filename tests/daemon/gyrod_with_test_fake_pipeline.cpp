// TEST ONLY: gyrod with the test fake pipeline ($GYROD_FAKE options) and, if
// $GYROD_FAKE_LEDS names a file, LEDs that append their levels to it. The daemon's
// end-to-end tests run this as a real process; it is never installed.
#include <cstdlib>

#include "daemon/gyrod_main.hpp"
#include "tests/daemon/file_led_backend.hpp"
#include "tests/daemon/test_fake_pipeline.hpp"

int main(int argc, char** argv) {
  using namespace gyrod::daemon;
  const char* fake = std::getenv("GYROD_FAKE");
  const std::string options = fake != nullptr ? fake : "";
  GyrodHooks hooks;
  hooks.make_pipeline = [options](const gyrod::config::Config& config) {
    return std::make_unique<testing::TestFakePipeline>(config, testing::FakePipelineOptions::parse(options));
  };
  if (const char* leds = std::getenv("GYROD_FAKE_LEDS")) {
    const std::string path = leds;
    hooks.make_leds = [path](const gyrod::config::LedConfig&) {
      return std::make_unique<testing::FileLedBackend>(path.c_str());
    };
  }
  return gyrod_main(argc, argv, hooks);
}
