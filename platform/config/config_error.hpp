#pragma once
// ConfigError: a configuration, calibration or target file (or a model about to be written to one) failed
// validation. Why one type: the process refuses to start on a bad file (ARCHITECTURE §5), and the operator must
// learn which file, key, value and bound were wrong from the message alone (HLR-CFG-001), e.g.
//   "calib.yaml: hub_T_left is not a rotation (det = 0.93, expected 1 +/- 1e-06)".
#include <stdexcept>
#include <string>

namespace rsms::config {

class ConfigError : public std::runtime_error {
 public:
  // file: the path as given; key: the file key (empty for the whole file); problem: what is wrong, as a
  // predicate on the key ("is missing", "is not a rotation"); value and bound: the offending value and what
  // was expected, either may be empty.
  ConfigError(std::string file, std::string key, std::string problem, std::string value, std::string bound);

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& bound() const noexcept { return bound_; }

 private:
  std::string file_;
  std::string key_;
  std::string value_;
  std::string bound_;
};

// Short number formatting for error messages ("0.93", "1e-06", "nan").
std::string format_number(double value);

}  // namespace rsms::config
