// The one option convention of every rsms command (tools/docs/README.md, "Options every command shares"): the
// usage line made from the option declarations, --json FILE for machine-readable output, --wait-for-readers,
// and the old spellings still accepted with a deprecation line. Every command is found from `rsms --help`, so a
// new command is held to the convention without a line here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using rsms::test::run_process;

namespace {

std::string temp(const std::string& name) { return ::testing::TempDir() + std::to_string(getpid()) + "_" + name; }

// The command names listed under "Commands:" by `rsms --help`.
std::vector<std::string> commands() {
  const auto list = run_process(RSMS_CLI_PATH, {"--help"});
  std::vector<std::string> names;
  std::istringstream in(list.output.substr(list.output.find("Commands:\n") + 10));
  for (std::string line; std::getline(in, line) && line.starts_with("  ");) {
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    if (name != "help") names.push_back(name);
  }
  return names;
}

// One command's --help, split into the usage line's words and the option table's declarations.
struct Help {
  std::vector<std::string> usage_words;         // "--duration", "S", "--quiet", "FILE.sqlite", ...
  std::map<std::string, std::string> declared;  // option name -> value name ("" for a switch), from the table
};

Help parse_help(const std::string& text) {
  Help h;
  const auto usage_end = text.find("\n\n");
  std::istringstream usage(text.substr(0, usage_end));
  for (std::string word; usage >> word;) {
    while (!word.empty() && (word.front() == '[' || word.front() == '(')) word.erase(0, 1);
    while (!word.empty() && (word.back() == ']' || word.back() == ')')) word.pop_back();
    if (!word.empty() && word != "Usage:" && word != "rsms") h.usage_words.push_back(word);
  }
  // Boost prints "  --name VALUE (=default)" padded to the description column, where the continuation lines of
  // the descriptions start; a name too long for the column has its description on the next line.
  std::vector<std::string> lines;
  std::istringstream table(text.substr(text.find("\nOptions:\n") + 10));
  for (std::string line; std::getline(table, line);) lines.push_back(line);
  std::size_t column = std::string::npos;
  for (const auto& line : lines) {
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && first > 2) column = std::min(column, first);      // a continuation line
    const auto gap = line.starts_with("  -") ? line.find("  ", 2) : std::string::npos;  // after "--name VALUE"
    if (gap != std::string::npos && line.find_first_not_of(' ', gap) != std::string::npos) {
      column = std::min(column, line.find_first_not_of(' ', gap));
    }
  }
  for (const auto& line : lines) {
    if (!line.starts_with("  --")) continue;
    std::string name_and_value = line.size() > column && line[column - 1] == ' ' ? line.substr(0, column) : line;
    name_and_value = name_and_value.substr(0, name_and_value.find(" (="));
    std::istringstream words(name_and_value);
    std::string name, value;
    words >> name >> value;
    h.declared[name.substr(2)] = value;
  }
  return h;
}

}  // namespace

TEST(CliConvention, EveryUsageLineListsExactlyTheDeclaredOptionsWithTheirValueNames) {
  RSMS_VERIFIES("LLR-CLI-060");
  const auto names = commands();
  ASSERT_GE(names.size(), 15u);
  for (const auto& command : names) {
    const auto r = run_process(RSMS_CLI_PATH, {command, "--help"});
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.output;
    const Help h = parse_help(r.output);
    ASSERT_FALSE(h.declared.empty()) << command << ": " << r.output;
    EXPECT_EQ(h.usage_words.front(), command) << r.output;
    std::map<std::string, std::string> in_usage;  // the options the usage line names, with the word after each
    std::vector<std::string> positional;          // the words before the first option: positional value names
    for (std::size_t i = 1; i < h.usage_words.size(); ++i) {
      const std::string& w = h.usage_words[i];
      if (!w.starts_with("--")) {
        if (in_usage.empty()) positional.push_back(w);
        continue;
      }
      const bool has_value = i + 1 < h.usage_words.size() && !h.usage_words[i + 1].starts_with("--");
      in_usage[w.substr(2)] = has_value ? h.usage_words[i + 1] : "";
    }
    for (const auto& [name, value] : h.declared) {
      if (name == "help") continue;
      EXPECT_NE(value, "arg") << command << " --" << name << " declares no value name";
      const auto found = in_usage.find(name);
      if (found == in_usage.end()) {  // a positional argument: the usage shows its value name alone
        EXPECT_NE(std::find(positional.begin(), positional.end(), value), positional.end())
            << command << ": --" << name << " is declared but not in the usage line:\n"
            << r.output;
        continue;
      }
      EXPECT_EQ(found->second, value) << command << " --" << name << ": usage and table disagree\n" << r.output;
    }
    for (const auto& [name, value] : in_usage) {
      EXPECT_EQ(h.declared.count(name), 1u)
          << command << ": the usage line names --" << name << ", which is not declared\n"
          << r.output;
    }
  }
}

TEST(CliConvention, MachineReadableOutputIsJsonFileAndReadersAreWaitedForWithOneSpelling) {
  RSMS_VERIFIES("LLR-CLI-061", "LLR-CLI-065");
  int with_json = 0;
  for (const auto& command : commands()) {
    const auto r = run_process(RSMS_CLI_PATH, {command, "--help"});
    const Help h = parse_help(r.output);
    for (const char* old_name : {"summary-json", "report", "json-out", "wait-readers"}) {
      EXPECT_EQ(h.declared.count(old_name), 0u) << command << " still declares --" << old_name;
    }
    if (h.declared.count("json") != 0) {
      EXPECT_EQ(h.declared.at("json"), "FILE") << command << ": --json takes a FILE";
      ++with_json;
    }
    if (h.declared.count("wait-for-readers") != 0) {
      EXPECT_EQ(h.declared.at("wait-for-readers"), "N") << command;
    }
  }
  // run, accuracy, estimation, pai, acquisition, health, campaign, estimate, calibrate, record, replay, info.
  EXPECT_GE(with_json, 12);
}

TEST(CliConvention, AnOldSpellingStillWorksAndSaysTheNewOneOnStderr) {
  RSMS_VERIFIES("LLR-CLI-062");
  const std::string json = temp("pai_old_spelling.json");
  std::filesystem::remove(json);
  // A domain of its own: nothing publishes there, so pai exits 1 after its second, with its summary written.
  const auto r = run_process(RSMS_CLI_PATH, {"pai", "--domain", std::to_string(100 + getpid() % 100), "--duration",
                                             "0.5", "--summary-json", json});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("rsms pai: --summary-json is deprecated, use --json\n"), std::string::npos) << r.output;
  std::ifstream in(json);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(written.find("\"revolutions_seen\": 0"), std::string::npos) << written;
  std::filesystem::remove(json);
}

TEST(CliConvention, QuietDropsThePerItemLinesAndKeepsTheSummary) {
  RSMS_VERIFIES("LLR-CLI-064");
  for (const char* command : {"run", "accuracy", "estimation", "pai", "acquisition", "health", "campaign", "estimate",
                              "calibrate", "render", "record", "replay", "export", "info", "topic"}) {
    const auto help = run_process(RSMS_CLI_PATH, {command, "--help"});
    EXPECT_EQ(parse_help(help.output).declared.count("quiet"), 1u) << command << " takes no --quiet";
  }
  const auto loud = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids"});
  const auto quiet = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids", "--quiet"});
  ASSERT_EQ(loud.exit_code, 0) << loud.output;
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_NE(loud.output.find("case |"), std::string::npos) << loud.output;
  EXPECT_EQ(quiet.output.find("case |"), std::string::npos) << quiet.output;
  // The summary is the same, line for line.
  const auto summary = [](const std::string& out) { return out.substr(out.find("\nsummary:")); };
  EXPECT_EQ(summary(quiet.output), summary(loud.output));
}
