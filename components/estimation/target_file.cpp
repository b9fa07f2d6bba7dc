#include "components/estimation/target_file.hpp"

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>

#include "components/estimation/file_storage_writer.hpp"
#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::estimation {

using config::ConfigError;
using config::format_number;

void validate_target_model(const TargetModel& target, std::string_view source) {
  const std::string file(source);
  if (target.pattern != Pattern::A && target.pattern != Pattern::B && target.pattern != Pattern::C) {
    throw ConfigError(file, "pattern", "is not a pattern", "", "A, B or C");
  }
  if (!std::isfinite(target.L1_mm) || !(target.L1_mm > 0.0) || target.L1_mm > kMaxPitchMm) {
    throw ConfigError(file, "L1_mm", "is out of range", format_number(target.L1_mm) + " mm",
                      "0 < L1_mm <= " + format_number(kMaxPitchMm) + " mm");
  }
  // Disks of diameter L2 at pitch L1 touch when L2 >= L1 and blobs would merge.
  if (!std::isfinite(target.L2_mm) || !(target.L2_mm > 0.0) || !(target.L2_mm < target.L1_mm)) {
    throw ConfigError(file, "L2_mm", "is out of range", format_number(target.L2_mm) + " mm",
                      "0 < L2_mm < L1_mm = " + format_number(target.L1_mm) + " mm");
  }
  for (int i = 0; i < kDiskCount; ++i) {
    const Eigen::Vector3d& p = target.p_f0_hub[static_cast<std::size_t>(i)];
    const std::string disk(1, kDiskLetters[static_cast<std::size_t>(i)]);
    if (!p.allFinite()) throw ConfigError(file, "p_f0", "is not finite", "disk " + disk, "finite numbers");
    if (p.norm() > kMaxTargetDistanceMm) {
      throw ConfigError(file, "p_f0", "is out of range", "|p_" + disk + "| = " + format_number(p.norm()) + " mm",
                        "<= " + format_number(kMaxTargetDistanceMm) + " mm");
    }
  }
  // Pairwise distances fix the shape up to a rigid motion (or a mirror image, which is a legitimate choice
  // of col_dir): this catches swapped rows, a wrong pitch or a scaled (inch/mm) file.
  for (int i = 0; i < kDiskCount; ++i) {
    for (int j = i + 1; j < kDiskCount; ++j) {
      const double d =
          (target.p_f0_hub[static_cast<std::size_t>(i)] - target.p_f0_hub[static_cast<std::size_t>(j)]).norm();
      const double expected = nominal_disk_distance_mm(i, j, target.L1_mm);
      if (std::abs(d - expected) > kTargetGeometryToleranceMm) {
        const std::string pair = std::string("|") + kDiskLetters[static_cast<std::size_t>(i)] + "-" +
                                 kDiskLetters[static_cast<std::size_t>(j)] + "|";
        throw ConfigError(file, "p_f0", "does not match L1_mm", pair + " = " + format_number(d) + " mm",
                          format_number(expected) + " +/- " + format_number(kTargetGeometryToleranceMm) + " mm");
      }
    }
  }
}

TargetModel load_target(const std::string& path) {
  const config::YamlFile reader(path);
  reader.reject_unknown_keys({"pattern", "L1_mm", "L2_mm", "p_f0"});
  TargetModel target;
  const std::string letter = reader.read_string("pattern");
  try {
    target.pattern = parse_pattern(letter);
  } catch (const std::invalid_argument&) {
    throw ConfigError(path, "pattern", "is not a pattern", "'" + letter + "'", "A, B or C");
  }
  target.L1_mm = reader.read_finite_double("L1_mm");
  target.L2_mm = reader.read_finite_double("L2_mm");
  const config::Matrix p = reader.read_matrix("p_f0", kDiskCount, 3);
  for (int i = 0; i < kDiskCount; ++i) {
    target.p_f0_hub[static_cast<std::size_t>(i)] = {p.at(i, 0), p.at(i, 1), p.at(i, 2)};
  }
  validate_target_model(target, path);
  return target;
}

void save_target(const std::string& path, const TargetModel& target) {
  validate_target_model(target, path);
  cv::FileStorage fs = open_for_writing(path);
  cv::Mat p(kDiskCount, 3, CV_64F);
  for (int i = 0; i < kDiskCount; ++i) {
    for (int c = 0; c < 3; ++c) p.at<double>(i, c) = target.p_f0_hub[static_cast<std::size_t>(i)](c);
  }
  fs << "pattern" << std::string(1, pattern_letter(target.pattern));
  fs << "L1_mm" << target.L1_mm;
  fs << "L2_mm" << target.L2_mm;
  fs << "p_f0" << p;
  fs.release();
}

}  // namespace rsms::estimation
