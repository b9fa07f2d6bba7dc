#include "components/estimation/file_storage_writer.hpp"

#include "platform/config/config_error.hpp"

namespace rsms::estimation {

cv::FileStorage open_for_writing(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw config::ConfigError(path, "", "cannot be written", e.err, "");
  }
  if (!fs.isOpened()) throw config::ConfigError(path, "", "cannot be written", "", "a writable path");
  return fs;
}

}  // namespace rsms::estimation
