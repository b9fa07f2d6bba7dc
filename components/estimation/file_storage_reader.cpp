#include "components/estimation/file_storage_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <utility>

#include "components/estimation/config_error.hpp"
#include "components/estimation/yaml_subset.hpp"

namespace rsms::estimation {
namespace {

// Reads `path` whole and gives its text to OpenCV only when it is inside the YAML subset of yaml_subset.hpp: OpenCV
// 4.6's parser hangs or crashes on some damaged files (LLR-BLD-007), which must be refused with their line instead.
cv::FileStorage parse_checked_yaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot be opened", "", "a readable YAML file");
  std::string text;  // up to one byte more than allowed: a longer file is refused
  char chunk[4096];
  while (text.size() <= kMaxYamlFileBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxYamlFileBytes) text.resize(kMaxYamlFileBytes + 1);
  if (in.bad()) throw ConfigError(path, "", "cannot be read", "", "a readable YAML file");
  if (const auto v = find_yaml_subset_violation(text)) {
    throw ConfigError(path, "", "is not in the YAML that RSMS reads",
                      "line " + std::to_string(v->line) + ", column " + std::to_string(v->column) + ": " + v->problem,
                      v->expected);
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const std::exception& e) {  // cv::Exception, and what the parser lets escape (std::length_error)
    throw ConfigError(path, "", "is not a valid OpenCV YAML file", e.what(), "");
  }
  if (!fs.isOpened()) throw ConfigError(path, "", "is not a valid OpenCV YAML file", "", "");
  return fs;
}

}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";  // printf may say "-nan"; the sign of a NaN means nothing
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

FileStorageReader::FileStorageReader(std::string path) : path_(std::move(path)), storage_(parse_checked_yaml(path_)) {}

void FileStorageReader::reject_unknown_keys(std::initializer_list<std::string_view> allowed) const {
  const cv::FileNode root = storage_.root();
  if (!root.isMap()) throw ConfigError(path_, "", "is not a map of keys", "", "");
  for (const cv::FileNode& child : root) {
    const std::string name = child.name();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw ConfigError(path_, name, "is not a known key", "", "one of " + list);
    }
  }
}

cv::FileNode FileStorageReader::node(const std::string& key) const {
  cv::FileNode n = storage_[key];
  if (n.empty() || n.isNone()) throw ConfigError(path_, key, "is missing", "", "");
  return n;
}

int FileStorageReader::read_int(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isInt()) throw ConfigError(path_, key, "is not an integer", "", "an integer");
  return static_cast<int>(n);
}

std::vector<std::string> FileStorageReader::keys() const {
  const cv::FileNode root = storage_.root();
  if (!root.isMap()) throw ConfigError(path_, "", "is not a map of keys", "", "");
  std::vector<std::string> out;
  for (const cv::FileNode& child : root) out.push_back(child.name());
  return out;
}

double FileStorageReader::read_finite_double(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isReal() && !n.isInt()) throw ConfigError(path_, key, "is not a number", "", "a finite number");
  const double value = static_cast<double>(n);
  if (!std::isfinite(value)) throw ConfigError(path_, key, "is not finite", format_number(value), "a finite number");
  return value;
}

std::string FileStorageReader::read_string(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isString()) throw ConfigError(path_, key, "is not a string", "", "a string");
  return static_cast<std::string>(n);
}

cv::Mat FileStorageReader::read_matrix(const std::string& key, int rows, int cols) const {
  const cv::FileNode n = node(key);
  const std::string expected = std::to_string(rows) + "x" + std::to_string(cols) + " opencv-matrix";
  // The declared size is checked before OpenCV reads the matrix: it allocates rows x cols before it reads the
  // data, so a damaged size would be a huge allocation (std::bad_alloc) instead of an error naming the key
  // (found by fuzz/).
  if (!n.isMap()) throw ConfigError(path_, key, "is not a matrix", "", expected);
  const cv::FileNode declared_rows = n["rows"];
  const cv::FileNode declared_cols = n["cols"];
  if (!declared_rows.isInt() || !declared_cols.isInt()) throw ConfigError(path_, key, "is not a matrix", "", expected);
  if (static_cast<int>(declared_rows) != rows || static_cast<int>(declared_cols) != cols) {
    throw ConfigError(
        path_, key, "has the wrong size",
        std::to_string(static_cast<int>(declared_rows)) + "x" + std::to_string(static_cast<int>(declared_cols)),
        std::to_string(rows) + "x" + std::to_string(cols));
  }
  cv::Mat raw;
  try {
    n >> raw;
  } catch (const cv::Exception&) {
    throw ConfigError(path_, key, "is not a matrix", "", expected);
  }
  if (raw.empty() || raw.channels() != 1) throw ConfigError(path_, key, "is not a matrix", "", expected);
  if (raw.rows != rows || raw.cols != cols) {
    throw ConfigError(path_, key, "has the wrong size", std::to_string(raw.rows) + "x" + std::to_string(raw.cols),
                      std::to_string(rows) + "x" + std::to_string(cols));
  }
  cv::Mat m;
  raw.convertTo(m, CV_64F);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double v = m.at<double>(r, c);
      if (!std::isfinite(v)) {
        throw ConfigError(path_, key, "is not finite",
                          "element (" + std::to_string(r) + "," + std::to_string(c) + ") = " + format_number(v),
                          "finite numbers");
      }
    }
  }
  return m;
}

cv::FileStorage open_for_reading(const std::string& path, const std::string& keys) {
  cv::FileStorage fs = parse_checked_yaml(path);
  if (!fs.root().isMap() && !fs.root().empty())
    throw ConfigError(path, "", "is not a map of keys", "", "a map of " + keys);
  return fs;
}

cv::FileStorage open_for_writing(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw ConfigError(path, "", "cannot be written", e.err, "");
  }
  if (!fs.isOpened()) throw ConfigError(path, "", "cannot be written", "", "a writable path");
  return fs;
}

}  // namespace rsms::estimation
