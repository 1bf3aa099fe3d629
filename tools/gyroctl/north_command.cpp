// gyroctl north FILE.json [--json]: reads a measurement set, computes the calibration
// constants, gyro north, W (and E, azimuth, grid bearing when given what they need)
// with first-order sigmas, the budget of s_W and a Monte Carlo cross-check.
#include <cerrno>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/north/north_solver.hpp"
#include "core/north/number_text.hpp"
#include "tools/gyroctl/north_input_json.hpp"
#include "tools/gyroctl/north_output_json.hpp"
#include "tools/gyroctl/north_table.hpp"
#include "tools/gyroctl/subcommands.hpp"

namespace gyrod::tools::gyroctl {

namespace {

struct NorthOptions {
  std::string file;
  bool json = false;
  std::size_t mc_samples = 100000;
  std::uint64_t seed = 1;
  double total_station_sigma_gon = -1.0;  ///< < 0: as in the file
};

constexpr const char* kDescription =
    "Calibration constants, gyro north and the azimuth from one measurement set (docs/north.md).\n"
    "FILE is a JSON object; every quantity is {\"value\": x, \"sigma\": s} (1 sigma, in the unit of its name):\n"
    "  calibration   w1, w2, w1k, w2k (rad/s; optional w1t, w2t), alpha_s1, alpha_s2 (gon), u1, u2 (incr)\n"
    "                or the known constants one_plus_kt_kk and c_gon_per_incr instead\n"
    "  azimuth       t_m, u (incr), alpha_s, z (gon)\n"
    "  beyond W      e_gon or known_azimuth_gon or known_grid_bearing_gon; meridian_convergence_gon\n"
    "  tracking north alpha_s_k (gon, the circle readings' mean), u_k (incr): compared with (15) in sigma\n"
    "  always        latitude_deg (a number, or a quantity) and scale_sign (+1 or -1)\n"
    "Results left out by the file are omitted (e.g. no azimuth: constants only); a quantity given two\n"
    "ways (frequencies and one_plus_kt_kk) is an error. Angles in gon, directions in [0, 400).\n"
    "Example: gyroctl north docs/examples/north-table3.json";

int run_north(const NorthOptions& options) {
  try {
    const MeasurementSetFile file = read_measurement_set(options.file);
    core::north::NorthInputs inputs = file.inputs;
    if (options.total_station_sigma_gon >= 0.0) {
      inputs = core::north::with_total_station_sigma(inputs, options.total_station_sigma_gon);
    }
    core::north::NorthResult result =
        core::north::solve_north(inputs, {.samples = options.mc_samples, .seed = options.seed});
    if (options.total_station_sigma_gon >= 0.0) {
      result.notes.insert(result.notes.begin(),
                          "what-if: every total-station reading given (alpha_s1, alpha_s2, alpha_s, z) with sigma " +
                              core::north::number_text(options.total_station_sigma_gon) + " gon");
    }
    // An export that used results despite the checks says so; so does north.
    if (file.meta.contains("marked") && file.meta.at("marked").is_object()) {
      std::vector<std::string> marks;
      for (const auto& [role, why] : file.meta.at("marked").items()) {
        const std::string id = file.meta.contains("sources") && file.meta.at("sources").is_object()
                                   ? file.meta.at("sources").value(role, std::string("?"))
                                   : std::string("?");
        marks.push_back("CAUTION: " + role + " " + id + " was named at the export despite the checks: " +
                        (why.is_string() ? why.get<std::string>() : std::string("?")));
      }
      result.notes.insert(result.notes.begin(), marks.begin(), marks.end());
    }
    if (options.json) {
      std::cout << north_result_to_json(result).dump(2) << '\n';
    } else {
      std::cout << "gyroctl north " << options.file << '\n' << north_result_table(result, inputs);
    }
    std::cout.flush();
    if (!std::cout) {
      std::cerr << "gyroctl north: cannot write the result to stdout\n";
      return 1;
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "gyroctl north: " << options.file << ": " << e.what() << '\n';
    return 2;
  } catch (const SystemError& e) {
    std::cerr << "gyroctl north: " << e.what() << '\n';
    // A file that is not there or cannot be opened is bad input like a bad quantity
    // (exit 2); an I/O error while reading it is the system's (exit 1).
    const int error = e.error_number();
    const bool input = error == ENOENT || error == ENOTDIR || error == EISDIR || error == EACCES || error == ELOOP ||
                       error == ENAMETOOLONG;
    return input ? 2 : 1;
  }
}

}  // namespace

void add_north_command(CLI::App& app) {
  auto options = std::make_shared<NorthOptions>();
  CLI::App* north = app.add_subcommand("north", kDescription);
  north
      ->add_option("FILE", options->file, "Measurement set (JSON), e.g. docs/examples/north-table3.json; - reads stdin")
      ->required();
  north->add_flag("--json", options->json, "Print the results as JSON instead of a table");
  north->add_option("--mc-samples", options->mc_samples, "Monte Carlo samples for the cross-check; 0: none")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  north->add_option("--seed", options->seed, "Monte Carlo seed (same seed, same numbers)")->capture_default_str();
  north
      ->add_option("--total-station-sigma", options->total_station_sigma_gon,
                   "What-if: give every total-station reading (alpha_s1, alpha_s2, alpha_s, z) this sigma in gon")
      ->check(CLI::NonNegativeNumber);
  north->callback([options] {
    if (const int code = run_north(*options); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace gyrod::tools::gyroctl
