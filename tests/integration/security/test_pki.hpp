#pragma once
// A fresh test PKI per test (platform/dds/security/make_test_pki.sh --fixtures) in a temporary folder, removed
// at the end: test keys are made when the tests run and never committed.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/subprocess.hpp"

namespace rsms::test {

class TestPki {
 public:
  // `payload_only`: the governance variant that encrypts the samples but not the RTPS messages around them.
  explicit TestPki(bool payload_only = false) {
    std::string pattern = (std::filesystem::temp_directory_path() / "rsms-pki-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp " + pattern);
    root_ = pattern;
    std::vector<std::string> args{dir(), "--fixtures"};
    if (payload_only) args.emplace_back("--payload-only");
    const auto made = run_process(RSMS_PKI_SCRIPT, args);
    if (made.exit_code != 0) throw std::runtime_error("make_test_pki.sh failed: " + made.output);
  }
  ~TestPki() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;

  // The security directory the script made.
  std::string dir() const { return (root_ / "pki").string(); }
  std::string file(const std::string& name) const { return (root_ / "pki" / name).string(); }
  std::string fixture(const std::string& name) const { return (root_ / "pki" / "fixtures" / name).string(); }

  // A copy of the security directory (without the CA keys) named `name`, in which the test may replace files.
  std::string copy(const std::string& name) const {
    const auto to = root_ / name;
    std::filesystem::create_directories(to);
    for (const auto& e : std::filesystem::directory_iterator(root_ / "pki")) {
      if (e.is_regular_file()) std::filesystem::copy_file(e.path(), to / e.path().filename());
    }
    return to.string();
  }
  // Replaces `name` in the copy `dir` with `source`.
  static void replace(const std::string& dir, const std::string& name, const std::string& source) {
    std::filesystem::copy_file(source, std::filesystem::path(dir) / name,
                               std::filesystem::copy_options::overwrite_existing);
  }

 private:
  std::filesystem::path root_;
};

}  // namespace rsms::test
