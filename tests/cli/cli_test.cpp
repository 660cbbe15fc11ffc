// The repmon program's own surface: help, version, unknown commands and flags.

#include <gtest/gtest.h>

#include "process.hpp"
#include "test_paths.hpp"

namespace repmon::testing {
namespace {

TEST(Cli, HelpListsEverySubcommand) {
  const ProcessResult r = RunRepmon({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"density", "distance", "cusum", "monitor"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
  }
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const ProcessResult r = RunRepmon({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("repmon ") + kRepmonVersion + "\n");
}

TEST(Cli, SubcommandHelpExplainsItsOptions) {
  const ProcessResult r = RunRepmon({"density", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--bandwidth"), std::string::npos);
}

TEST(Cli, UnknownSubcommandIsOneLineAndExitTwo) {
  const ProcessResult r = RunRepmon({"nosuch"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("nosuch"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, UnknownFlagIsOneLineAndExitTwo) {
  const ProcessResult r = RunRepmon({"density", "--input", "x.csv", "--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos);
}

TEST(Cli, NoSubcommandIsAnError) {
  const ProcessResult r = RunRepmon({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace repmon::testing
