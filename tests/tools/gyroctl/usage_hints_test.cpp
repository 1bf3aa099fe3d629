// gyroctl's hints for a refused command line: "did you mean" over whatever subcommands
// and options an App has registered (here a made-up one, so the hints cannot be tied to
// gyroctl's own list), and the decimal-comma hint.
#include "tools/gyroctl/usage_hints.hpp"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gyrod::tools::gyroctl {
namespace {

using ::testing::HasSubstr;

struct MadeUpCli {
  CLI::App app{"made up"};
  double level = 0.0;
  int count = 0;
  bool quiet = false;
  std::string file;
  MadeUpCli() {
    CLI::App* measure = app.add_subcommand("measure", "");
    measure->add_option("--level", level, "")->check(CLI::Range(0.0, 400.0));
    measure->add_flag("-q,--quiet", quiet, "");
    measure->add_option("FILE", file, "");
    CLI::App* wait = app.add_subcommand("wait-converged", "");
    wait->add_option("--count", count, "");
  }
  // CLI11's message and our hints for `args`.
  std::string hints(const std::vector<std::string>& args) {
    std::vector<const char*> argv{"gyroctl"};
    for (const auto& a : args) argv.push_back(a.c_str());
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
      return usage_hints(app, args, e.what());
    }
    return "parsed";
  }
};

TEST(UsageHints, SuggestsTheNearestRegisteredSubcommand) {
  EXPECT_EQ(MadeUpCli().hints({"mesure"}), "gyroctl: no subcommand 'mesure'; did you mean 'measure'?\n");
  EXPECT_EQ(MadeUpCli().hints({"wait-convergd", "--count", "3"}),
            "gyroctl: no subcommand 'wait-convergd'; did you mean 'wait-converged'?\n");
  EXPECT_EQ(MadeUpCli().hints({"frobnicate"}), "");  // nothing near: no guess
}

TEST(UsageHints, SuggestsTheNearestOptionOfTheSubcommandGiven) {
  EXPECT_EQ(MadeUpCli().hints({"measure", "--levl", "3"}),
            "gyroctl measure: no option --levl; did you mean --level?\n");
  EXPECT_EQ(MadeUpCli().hints({"measure", "--quite"}), "gyroctl measure: no option --quite; did you mean --quiet?\n");
  EXPECT_EQ(MadeUpCli().hints({"wait-converged", "--cont=3"}),
            "gyroctl wait-converged: no option --cont; did you mean --count?\n");
  // --count belongs to the other subcommand: not suggested for measure's --coutn.
  EXPECT_THAT(MadeUpCli().hints({"measure", "--coutn", "3"}), ::testing::Not(HasSubstr("--count")));
}

TEST(UsageHints, NamesADecimalComma) {
  EXPECT_EQ(MadeUpCli().hints({"measure", "--level", "307,2"}),
            "gyroctl measure: '307,2' has a decimal comma: gyroctl reads numbers with a decimal point (307.2)\n");
  EXPECT_THAT(MadeUpCli().hints({"measure", "--level=307,2"}), HasSubstr("(307.2)"));
  // A comma in a word CLI11 did not refuse is not a number gone wrong.
  EXPECT_EQ(MadeUpCli().hints({"measure", "a,b", "--levl", "1"}),
            "gyroctl measure: no option --levl; did you mean --level?\n");
  EXPECT_EQ(MadeUpCli().hints({"measure", "--level", "307.2"}), "parsed");
}

TEST(UsageHints, RecognisesDecimalCommaNumbers) {
  EXPECT_TRUE(is_decimal_comma_number("307,2"));
  EXPECT_TRUE(is_decimal_comma_number("-0,5"));
  EXPECT_FALSE(is_decimal_comma_number("307.2"));
  EXPECT_FALSE(is_decimal_comma_number("1,2,3"));
  EXPECT_FALSE(is_decimal_comma_number(",5"));
  EXPECT_FALSE(is_decimal_comma_number("a,b"));
}

}  // namespace
}  // namespace gyrod::tools::gyroctl
