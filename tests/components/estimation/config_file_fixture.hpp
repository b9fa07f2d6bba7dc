#pragma once
// Helpers for the calibration and target file tests: a private temporary directory and YAML text in
// cv::FileStorage's own syntax, so that each test can corrupt exactly one key of an otherwise valid file.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

namespace rsms::estimation::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("rsms-geometry-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string yaml_number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string s = buffer;
  if (s == "nan") return ".nan";
  if (s == "inf") return ".inf";
  if (s.find_first_of(".e") == std::string::npos) s += ".";  // keep it a real for FileStorage
  return s;
}

inline std::string yaml_matrix(const Eigen::MatrixXd& m) {
  std::ostringstream out;
  out << "!!opencv-matrix\n   rows: " << m.rows() << "\n   cols: " << m.cols() << "\n   dt: d\n   data: [ ";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      out << yaml_number(m(r, c)) << ((r == m.rows() - 1 && c == m.cols() - 1) ? " ]" : ", ");
    }
  }
  return out.str();
}

// key -> value text, written in insertion order given by `order`.
inline void write_yaml(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries) {
  std::ofstream out(path);
  out << "%YAML:1.0\n---\n";
  for (const auto& [key, value] : entries) out << key << ": " << value << "\n";
}

}  // namespace rsms::estimation::testing
