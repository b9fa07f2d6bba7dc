#pragma once
// Writing calibration, target and fixture files with OpenCV's FileStorage: its YAML is the files' format, byte for
// byte (OpenCV reads what we write and we read what OpenCV writes). Reading goes through platform/config (yaml-cpp).
#include <opencv2/core.hpp>

#include <string>

namespace rsms::estimation {

// Opens `path` for writing as OpenCV YAML; throws config::ConfigError naming the file when it cannot.
cv::FileStorage open_for_writing(const std::string& path);

}  // namespace rsms::estimation
