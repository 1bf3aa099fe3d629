#include "tools/gyroctl/command_support.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.hpp"
#include "tools/gyroctl/gyrod_client.hpp"

namespace gyrod::tools::gyroctl {

void add_socket_option(CLI::App* command, std::string& socket) {
  command->add_option(
      "--socket", socket,
      std::string("gyrod's socket (default: $") + kSocketEnvironment + ", else " + kDefaultSocket + ")");
}

void add_metadata_options(CLI::App* command, MetadataOptions& m) {
  command->add_option("--alpha-s", m.alpha_s_gon, "Direction of the scale's zero on the total station (aS), gon")
      ->check(CLI::Range(0.0, 400.0));
  command
      ->add_option("--alpha-s-sigma", m.alpha_s_sigma_gon, "Its sigma, gon (default: gyrod's site.reading_sigma_gon)")
      ->check(CLI::PositiveNumber)
      ->needs("--alpha-s");
  command->add_option("--z", m.z_gon, "Pointing to the terrestrial target (Z), gon, for an azimuth")
      ->check(CLI::Range(0.0, 400.0));
  command->add_option("--z-sigma", m.z_sigma_gon, "Its sigma, gon")->check(CLI::PositiveNumber)->needs("--z");
  auto* w1k = command->add_option("--w1k", m.w1k_rad_s,
                                  "Tracking: slow frequency w1K from the total-station readings over time, rad/s");
  w1k->check(CLI::PositiveNumber);
  command->add_option("--w1k-sigma", m.w1k_sigma_rad_s, "Its sigma, rad/s (required with --w1k)")
      ->check(CLI::PositiveNumber)
      ->needs(w1k);
  w1k->needs("--w1k-sigma");
  command->add_option("--note", m.note, "Free text kept with the result (station, setting, ...)");
}

void add_metadata(const MetadataOptions& m, nlohmann::json& request) {
  if (m.alpha_s_gon) request["alpha_s"] = *m.alpha_s_gon;
  if (m.alpha_s_sigma_gon) request["alpha_s_sigma"] = *m.alpha_s_sigma_gon;
  if (m.z_gon) request["z"] = *m.z_gon;
  if (m.z_sigma_gon) request["z_sigma"] = *m.z_sigma_gon;
  if (m.w1k_rad_s) request["w1k"] = *m.w1k_rad_s;
  if (m.w1k_sigma_rad_s) request["w1k_sigma"] = *m.w1k_sigma_rad_s;
  if (m.note) request["note"] = *m.note;
}

int guarded(const std::string& name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "gyroctl " << name << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const GyrodError& e) {
    std::cerr << "gyroctl " << name << ": gyrod: " << e.what() << '\n';
    return kExitFailure;
  } catch (const SystemError& e) {
    // gyroctl's own messages already say what errno means and what to do.
    const std::string what = e.what();
    const char* reason = std::strerror(e.error_number());
    std::cerr << "gyroctl " << name << ": " << what;
    if (e.error_number() != 0 && what.find(reason) == std::string::npos && what.find(": ") == std::string::npos) {
      std::cerr << ": " << reason;
    }
    std::cerr << '\n';
    return kExitFailure;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "gyroctl " << name << ": gyrod sent a record this gyroctl cannot read (" << e.what() << ")\n";
    return kExitFailure;
  }
}

void exit_with(int code) {
  if (code != 0) throw CLI::RuntimeError(code);
}

void write_file_whole(const std::string& path, const std::string& text, bool force) {
  namespace fs = std::filesystem;
  if (!force && fs::exists(path)) {
    throw InputError("-o " + path + ": the file exists; choose another name or add --force");
  }
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw SystemError("cannot write " + partial, errno != 0 ? errno : EIO);
  }
  std::error_code error;
  fs::rename(partial, path, error);
  if (error) {
    fs::remove(partial, error);
    throw SystemError("cannot create " + path, EIO);
  }
}

}  // namespace gyrod::tools::gyroctl
