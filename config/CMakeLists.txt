# gyrod_config: the TOML configuration. -> core
add_library(gyrod_config STATIC
  config.cpp
  config_loader.cpp
  readout_settings.cpp
  source_uri.cpp
  toml_section.cpp
)
gyrod_target_defaults(gyrod_config)
target_link_libraries(gyrod_config
  PUBLIC gyrod_core
  PRIVATE tomlplusplus::tomlplusplus)
