// The config loader: any text is a Config or an InputError naming the file; and what
// it accepts, the pointer readout takes (one validation for --check-config and start-up).
#include <string_view>

#include "config/config_loader.hpp"
#include "config/readout_settings.hpp"
#include "core/error.hpp"
#include "tests/fuzz/fuzz_target.hpp"

GYROD_FUZZ_TARGET(config_loader) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gyrod::config::Config config;
  try {
    config = gyrod::config::parse_config(text, "fuzz.toml");
  } catch (const gyrod::InputError& e) {
    gyrod::fuzz::require(std::string_view(e.what()).rfind("fuzz.toml", 0) == 0, "a message without the file");
    return 0;
  }
  try {
    gyrod::core::readout::validate(gyrod::config::readout_settings(config));
  } catch (const gyrod::InputError&) {
    gyrod::fuzz::require(false, "the loader accepted a config the readout refuses");
  }
  return 0;
}
