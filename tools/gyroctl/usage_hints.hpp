#pragma once
// Hints for a command line gyroctl refused: "did you mean" for a mistyped subcommand or
// option (over whatever subcommands and options are registered, core/near_miss's
// search), and a decimal comma (307,2) where a number with a point was meant.

#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace gyrod::tools::gyroctl {

/// Lines to print after CLI11's own message `error` for the arguments `args` (argv
/// without the program name): each ends with '\n'; empty when there is nothing to add.
[[nodiscard]] std::string usage_hints(const CLI::App& app, const std::vector<std::string>& args,
                                      std::string_view error);

/// True if `text` is a number written with a decimal comma ("307,2", "-0,5").
[[nodiscard]] bool is_decimal_comma_number(std::string_view text);

}  // namespace gyrod::tools::gyroctl
