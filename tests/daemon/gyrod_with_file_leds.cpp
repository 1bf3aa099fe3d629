// TEST ONLY: the shipped gyrod (the real pipeline, daemon/pipeline_factory.hpp) with
// LEDs that append their levels to the file $GYROD_FAKE_LEDS names, so end-to-end tests
// can check what the LEDs showed and their exit state. The shipped executable has no
// such hook (daemon/gyrod.cpp): only this test binary differs, in the LED backend.
#include <cstdlib>
#include <string>

#include "daemon/gyrod_main.hpp"
#include "daemon/pipeline_factory.hpp"
#include "tests/daemon/file_led_backend.hpp"

int main(int argc, char** argv) {
  using namespace gyrod::daemon;
  GyrodHooks hooks{make_pipeline, {}};
  if (const char* leds = std::getenv("GYROD_FAKE_LEDS")) {
    const std::string path = leds;
    hooks.make_leds = [path](const gyrod::config::LedConfig&) {
      return std::make_unique<testing::FileLedBackend>(path.c_str());
    };
  }
  return gyrod_main(argc, argv, hooks);
}
