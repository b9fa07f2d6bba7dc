// The rsms executable as a user meets it: help, version, exit codes and messages for mistakes.
#include <gtest/gtest.h>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using rsms::test::run_process;

TEST(RsmsCli, HelpListsCommandsAndExitsZero) {
  RSMS_VERIFIES("LLR-CLI-001");
  const auto r = run_process(RSMS_CLI_PATH, {"--help"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Usage: rsms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Commands:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Exit codes: 0 ok, 1 failure, 2 usage error"), std::string::npos);
}

TEST(RsmsCli, VersionPrintsProjectVersion) {
  RSMS_VERIFIES("LLR-CLI-001");
  const auto r = run_process(RSMS_CLI_PATH, {"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, std::string("rsms ") + RSMS_VERSION + "\n");
}

TEST(RsmsCli, UnknownOptionExitsTwoAndNamesIt) {
  RSMS_VERIFIES("LLR-CLI-002");
  const auto r = run_process(RSMS_CLI_PATH, {"--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown option '--frobnicate'"), std::string::npos) << r.output;
}

TEST(RsmsCli, UnknownCommandExitsTwoAndNamesIt) {
  RSMS_VERIFIES("LLR-CLI-002");
  const auto r = run_process(RSMS_CLI_PATH, {"fly"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'fly'"), std::string::npos) << r.output;
}

TEST(RsmsCli, NoArgumentsIsAUsageError) {
  RSMS_VERIFIES("LLR-CLI-002");
  const auto r = run_process(RSMS_CLI_PATH, {});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("Usage: rsms"), std::string::npos);
}

TEST(RsmsCli, EverySubcommandHasHelp) {
  RSMS_VERIFIES("LLR-CLI-001");
  const auto list = run_process(RSMS_CLI_PATH, {"--help"});
  // Each line "  NAME  summary" below "Commands:" names a subcommand whose --help must work.
  const auto start = list.output.find("Commands:\n");
  ASSERT_NE(start, std::string::npos);
  std::size_t pos = start + 10;
  int checked = 0;
  while (pos < list.output.size() && list.output.compare(pos, 2, "  ") == 0) {
    const auto name_end = list.output.find(' ', pos + 2);
    const std::string name = list.output.substr(pos + 2, name_end - pos - 2);
    const auto r = run_process(RSMS_CLI_PATH, {name, "--help"});
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
    EXPECT_NE(r.output.find("Usage: rsms"), std::string::npos) << name << ": " << r.output;
    pos = list.output.find('\n', pos) + 1;
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

TEST(RsmsCli, HelpOfUnknownCommandIsAUsageError) {
  RSMS_VERIFIES("LLR-CLI-002");
  const auto r = run_process(RSMS_CLI_PATH, {"help", "fly"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'fly'"), std::string::npos) << r.output;
}
