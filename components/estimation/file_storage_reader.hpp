#pragma once
// FileStorageReader: reads typed values from an OpenCV FileStorage YAML file and turns every failure into a
// ConfigError naming the file and the key. Shared by the calibration and target loaders so both report
// missing, unknown, mistyped and non-finite keys the same way.
#include <opencv2/core.hpp>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace rsms::estimation {

class FileStorageReader {
 public:
  // Opens path for reading; throws ConfigError when it cannot be opened or parsed.
  explicit FileStorageReader(std::string path);

  // Throws ConfigError for any top-level key not in `allowed` (a misspelt key is a mistake, not an extra).
  void reject_unknown_keys(std::initializer_list<std::string_view> allowed) const;
  // The top-level keys, in file order (throws ConfigError when the file is not a map).
  std::vector<std::string> keys() const;

  int read_int(const std::string& key) const;
  double read_finite_double(const std::string& key) const;
  std::string read_string(const std::string& key) const;
  // A rows x cols matrix of finite numbers, converted to CV_64F.
  cv::Mat read_matrix(const std::string& key, int rows, int cols) const;

  const std::string& path() const noexcept { return path_; }

 private:
  cv::FileNode node(const std::string& key) const;

  std::string path_;
  cv::FileStorage storage_;
};

// Short number formatting for error messages ("0.93", "1e-06").
std::string format_number(double value);

// Opens `path` for reading as OpenCV YAML for a loader that walks the top-level keys itself; throws ConfigError
// naming the file when it cannot be read (any exception of the parser included) or when its top level is neither
// a map nor empty (naming the children of such a root throws out of OpenCV). `keys`: what the map should hold,
// for the message.
cv::FileStorage open_for_reading(const std::string& path, const std::string& keys);

// Opens `path` for writing as OpenCV YAML; throws ConfigError naming the file when it cannot.
cv::FileStorage open_for_writing(const std::string& path);

}  // namespace rsms::estimation
