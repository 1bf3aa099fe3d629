#include "tools/gyroctl/usage_hints.hpp"

#include <algorithm>
#include <cctype>
#include <functional>

#include "core/near_miss.hpp"

namespace gyrod::tools::gyroctl {

namespace {

bool is_digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}

// "-5" and "-0.5" are values (negative numbers), not options.
bool looks_like_option(std::string_view arg) {
  return arg.size() > 1 && arg.front() == '-' && !is_digit(arg[1]) && arg[1] != '.' && arg[1] != ',';
}

// The option `arg` names (up to '=') in `command` or the commands it belongs to.
const CLI::Option* find_option(const CLI::App* command, std::string_view name) {
  for (const CLI::App* c = command; c != nullptr; c = c->get_parent()) {
    if (const CLI::Option* o = c->get_option_no_throw(std::string(name)); o != nullptr) return o;
  }
  return nullptr;
}

std::vector<std::string> option_names(const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::App* c = command; c != nullptr; c = c->get_parent()) {
    for (const CLI::Option* o : c->get_options()) {
      for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
      for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    }
  }
  return names;
}

std::vector<std::string> subcommand_names(const CLI::App* command) {
  std::vector<std::string> names;
  const std::function<bool(const CLI::App*)> all;
  for (const CLI::App* sub : command->get_subcommands(all)) names.push_back(sub->get_name());
  return names;
}

std::string full_name(const CLI::App* command) {
  std::string name;
  for (const CLI::App* c = command; c != nullptr; c = c->get_parent()) {
    name = c->get_parent() == nullptr ? (name.empty() ? "gyroctl" : "gyroctl " + name)
                                      : (name.empty() ? c->get_name() : c->get_name() + " " + name);
  }
  return name;
}

}  // namespace

bool is_decimal_comma_number(std::string_view text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) text.remove_prefix(1);
  const std::size_t comma = text.find(',');
  if (comma == std::string_view::npos || comma == 0 || comma + 1 == text.size()) return false;
  const auto digits = [](std::string_view s) { return std::all_of(s.begin(), s.end(), is_digit); };
  return digits(text.substr(0, comma)) && digits(text.substr(comma + 1));
}

std::string usage_hints(const CLI::App& app, const std::vector<std::string>& args, std::string_view error) {
  std::string hints;
  const CLI::App* command = &app;
  bool positional_seen = false;  // after a subcommand's first positional, words are values
  const auto check_value = [&](std::string_view value) {
    const std::size_t equals = value.find('=');
    if (looks_like_option(value) && equals != std::string_view::npos) value.remove_prefix(equals + 1);
    if (!is_decimal_comma_number(value) || error.find(value) == std::string_view::npos) return;
    std::string point(value);
    std::replace(point.begin(), point.end(), ',', '.');
    hints += full_name(command) + ": '" + std::string(value) +
             "' has a decimal comma: gyroctl reads numbers with a decimal point (" + point + ")\n";
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") break;
    if (looks_like_option(arg)) {
      const std::string name = arg.substr(0, arg.find('='));
      if (const CLI::Option* option = find_option(command, name); option != nullptr) {
        // Its value is the next word (unless given as --name=value): not a subcommand.
        if (arg.find('=') != std::string::npos) {
          check_value(arg);
        } else if (option->get_items_expected_min() > 0 && i + 1 < args.size()) {
          check_value(args[++i]);
        }
        continue;
      }
      const std::vector<std::string> known = option_names(command);
      if (const auto near = core::nearest_name(name, known)) {
        hints += full_name(command) + ": no option " + name + "; did you mean " + std::string(*near) + "?\n";
      }
      continue;
    }
    if (!positional_seen) {
      const auto named = command->get_subcommands([&arg](const CLI::App* sub) { return sub->check_name(arg); });
      if (!named.empty()) {
        command = named.front();
        continue;
      }
      if (command == &app) {
        const std::vector<std::string> known = subcommand_names(command);
        if (const auto near = core::nearest_name(arg, known)) {
          hints += "gyroctl: no subcommand '" + arg + "'; did you mean '" + std::string(*near) + "'?\n";
        }
        break;  // the rest belongs to a subcommand we do not know
      }
      positional_seen = true;
    }
    check_value(arg);
  }
  return hints;
}

}  // namespace gyrod::tools::gyroctl
