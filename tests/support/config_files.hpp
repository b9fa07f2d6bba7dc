#pragma once
// The configuration tests' files: a YAML file in the project's dialect written to the test's temporary folder, and
// the refusal a loader gives for one (the tests of every parameter table quote these messages).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "platform/config/config_error.hpp"

namespace rsms::test {

// "<TempDir><prefix>-<pid>-<name>.yaml" holding the "%YAML:1.0" header and `body`; the path.
inline std::string write_config_yaml(const std::string& prefix, const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + prefix + "-" + std::to_string(getpid()) + "-" + name + ".yaml";
  std::ofstream(path) << "%YAML:1.0\n---\n" << body;
  return path;
}

// The ConfigError message of load(path) for such a file, or "" when it loads; the file is removed either way.
template <typename Load>
std::string config_load_error(const std::string& prefix, const std::string& name, const std::string& body, Load load) {
  const std::string path = write_config_yaml(prefix, name, body);
  std::string message;
  try {
    load(path);
  } catch (const rsms::config::ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

}  // namespace rsms::test
