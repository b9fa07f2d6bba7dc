#pragma once
// Small readers and writers for the files the process and tool tests check (JSON: json_files.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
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

// Writes `text` to `path`, creating its folders (for the small project trees the tool tests build).
inline void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// An empty folder under the system's temporary folder named after `prefix`, the running test and this process
// (so that parallel test processes never share one); removed first if an earlier run left it behind.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      (prefix + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace rsms::test
