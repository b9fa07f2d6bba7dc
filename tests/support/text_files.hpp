#pragma once
// Small readers for the files and JSON summaries the process tests check.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace rsms::test {

// The whole file as text ("" when it cannot be read).
inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first integer value of "key" in `json`, -1 when there is none.
inline long long json_integer(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key + "\": (-?[0-9]+)");
  std::smatch m;
  if (!std::regex_search(json, m, pattern)) return -1;
  return std::stoll(m[1]);
}

}  // namespace rsms::test
