#pragma once
// What gyroctl's socket subcommands share: the --socket option, the measurement
// metadata options (START, STOP, RECORD), and one way to turn errors into a message on
// stderr and an exit status (0 done, 1 gyrod refused or cannot be reached, 2 bad input).

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Adds --socket PATH (default: $GYROD_SOCKET, else /run/gyrod/gyrod.sock).
void add_socket_option(CLI::App* command, std::string& socket);

/// Metadata of a measurement (docs/protocol.md, START/STOP/ANNOTATE).
struct MetadataOptions {
  std::optional<double> alpha_s_gon;
  std::optional<double> alpha_s_sigma_gon;
  std::optional<double> z_gon;
  std::optional<double> z_sigma_gon;
  std::optional<double> w1k_rad_s;
  std::optional<double> w1k_sigma_rad_s;
  std::optional<std::string> note;
};
void add_metadata_options(CLI::App* command, MetadataOptions& metadata);
/// Adds the given metadata to a request object.
void add_metadata(const MetadataOptions& metadata, nlohmann::json& request);

/// Runs `body`; prints what went wrong as "gyroctl NAME: ..." and returns the exit status.
int guarded(const std::string& name, const std::function<int()>& body);
/// Writes `text` to `path` whole or not at all (PATH.partial, then renamed); an existing
/// file only with `force` (else InputError naming -o and the fix).
void write_file_whole(const std::string& path, const std::string& text, bool force);
/// In a CLI11 callback: ends gyroctl with `code` unless it is 0.
void exit_with(int code);

}  // namespace gyrod::tools::gyroctl
