// The somaplan command line as CLI11 parses it (planner/cli/commands.h): both option forms,
// '-' for standard input wherever a file is read, generated help, and bad usage as exit 2 with
// a message naming the option. Run as the real binary.
#include <gtest/gtest.h>

#include <string>

#include "process.h"

namespace somaplan {
namespace {

// A shell line, so that files can come in on standard input; $S is the somaplan binary.
testing::Result sh(const std::string& line) {
  return testing::run({"/bin/sh", "-c", "S=" + testing::bin("somaplan") + "; " + line});
}

TEST(OptionsCli, ShapeFileFromStandardInput) {
  // `figures cube` draws the cube as layered text, which --shape-file reads back.
  const testing::Result r = sh("$S figures cube | $S solve --shape-file - --count");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "11520\n");
}

TEST(OptionsCli, LayoutAndPlanFromStandardInput) {
  const testing::Result advised =
      sh("$S advise --shape cube --json | $S plan --shape cube "
         "--layout - --json | $S check -");
  ASSERT_EQ(advised.status, 0) << advised.err;
  EXPECT_EQ(advised.out, "OK\n");
  const testing::Result two =
      sh("$S figures cube | $S solve --shape-file - --parts-file - </dev/null");
  EXPECT_EQ(two.status, 2);
  EXPECT_NE(two.err.find("standard input"), std::string::npos) << two.err;
}

TEST(OptionsCli, EqualsAndSpaceFormsAgree) {
  const testing::Result spaced = sh("$S solve --shape cube --threads 1 --count");
  const testing::Result equals = sh("$S solve --shape=cube --threads=1 --count");
  ASSERT_EQ(spaced.status, 0) << spaced.err;
  ASSERT_EQ(equals.status, 0) << equals.err;
  EXPECT_EQ(equals.out, spaced.out);
  EXPECT_EQ(equals.out, "11520\n");
}

TEST(OptionsCli, BadUsageIsExitTwoNamingTheOption) {
  struct Case {
    const char* line;
    const char* named;
  };
  const Case cases[] = {
      {"$S solve --shape cube --threads 0", "--threads"},
      {"$S solve --shape cube --threads many", "--threads"},
      {"$S solve --shape cube --bogus", "--bogus"},
      {"$S solve --shape cube --shape-file x.json", "--shape"},
      {"$S solve --shape cube --all --first", "--all"},
      {"$S plan --shape cube --best", "--best"},
      {"$S plan --shape cube --text", "--val2"},
      {"$S val2", "PLAN.json"},
      {"$S nosuchcommand", "nosuchcommand"},
      {"$S", "subcommand"},
  };
  for (const Case& c : cases) {
    const testing::Result r = sh(c.line);
    EXPECT_EQ(r.status, 2) << c.line << "\n" << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.line << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.line << "\n" << r.out;
  }
}

TEST(OptionsCli, HelpIsGeneratedFromTheOptions) {
  const testing::Result top = sh("$S --help");
  ASSERT_EQ(top.status, 0) << top.err;
  for (const char* command : {"solve", "plan", "census", "check", "figures", "val2", "advise"})
    EXPECT_NE(top.out.find(command), std::string::npos) << command << "\n" << top.out;
  const testing::Result solve = sh("$S solve --help");
  ASSERT_EQ(solve.status, 0) << solve.err;
  for (const char* option : {"--shape-file", "--parts", "--threads", "--distinct", "--json"})
    EXPECT_NE(solve.out.find(option), std::string::npos) << option << "\n" << solve.out;
  const testing::Result version = sh("$S --version");
  ASSERT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("somaplan 0.", 0), 0u) << version.out;
}

}  // namespace
}  // namespace somaplan
