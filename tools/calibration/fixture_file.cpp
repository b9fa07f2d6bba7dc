#include "tools/calibration/fixture_file.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>

#include "components/estimation/file_storage_writer.hpp"
#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"
#include "simulation/camera_blobs.hpp"

namespace rsms::calibration {
namespace {

using config::ConfigError;

std::string resolve(const std::string& base_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(base_file).parent_path() / p).lexically_normal().string();
}

double view_number(const std::string& file, const config::YamlNode& view, const std::string& key, int i) {
  const config::YamlNode n = view[key];
  const std::string name = "views[" + std::to_string(i) + "]." + key;
  if (!n.is_number()) throw ConfigError(file, name, "is missing or not a number", "", "");
  const double v = n.number();
  if (!std::isfinite(v) || std::abs(v) > 90.0) {
    throw ConfigError(file, name, "is out of range", config::format_number(v), "-90..90 deg");
  }
  return v;
}

std::string view_text(const std::string& file, const config::YamlNode& view, const std::string& key, int i) {
  const config::YamlNode n = view[key];
  if (!n.is_text() || n.text().empty()) {
    throw ConfigError(file, "views[" + std::to_string(i) + "]." + key, "is missing or not a file name", "", "");
  }
  return n.text();
}

}  // namespace

FixtureSpec load_fixture(const std::string& path) {
  const config::YamlFile reader(path);
  reader.reject_unknown_keys({"target", "nominal_hub_T_left", "threshold", "views"});
  FixtureSpec spec;
  spec.path = path;
  spec.target_path = resolve(path, reader.read_string("target"));
  const config::Matrix m = reader.read_matrix("nominal_hub_T_left", 4, 4);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = m.at(r, c);
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      std::abs(R.determinant() - 1.0) > 1e-6 ||
      (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw ConfigError(path, "nominal_hub_T_left", "is not a rigid transform", "",
                      "an orthonormal rotation with det 1 within 1e-6 and a last row 0 0 0 1");
  }
  spec.nominal_hub_T_left.matrix() = T;
  if (!reader["threshold"].absent()) {
    spec.threshold = reader.read_int("threshold");
    if (spec.threshold < 1 || spec.threshold > 255) {
      throw ConfigError(path, "threshold", "is out of range", std::to_string(spec.threshold), "1..255");
    }
  }
  const config::YamlNode views = reader["views"];
  if (!views.is_sequence() || views.size() == 0) {
    throw ConfigError(path, "views", "is missing or empty", "", "a list of image pairs at known poses");
  }
  for (int i = 0; i < static_cast<int>(views.size()); ++i) {
    const config::YamlNode v = views[static_cast<std::size_t>(i)];
    FixtureImagePair p;
    p.left_path = resolve(path, view_text(path, v, "left", i));
    p.right_path = resolve(path, view_text(path, v, "right", i));
    p.pose = {view_number(path, v, "lag_deg", i), view_number(path, v, "flap_deg", i),
              view_number(path, v, "pitch_deg", i)};
    if (const config::YamlNode t_mm = v["t_mm"]; !t_mm.absent()) {
      std::vector<double> t;
      for (std::size_t k = 0; k < t_mm.size(); ++k) t.push_back(t_mm[k].is_number() ? t_mm[k].number() : NAN);
      if (!t_mm.is_sequence() || t.size() != 3 || !std::isfinite(t[0] + t[1] + t[2])) {
        throw ConfigError(path, "views[" + std::to_string(i) + "].t_mm", "is not 3 finite numbers", "", "[x, y, z] mm");
      }
      p.t_mm = {t[0], t[1], t[2]};
    }
    spec.views.push_back(p);
  }
  return spec;
}

void save_fixture(const std::string& path, const FixtureSpec& spec) {
  cv::FileStorage fs = estimation::open_for_writing(path);
  fs << "target" << spec.target_path;
  cv::Mat T;
  cv::eigen2cv(Eigen::Matrix4d(spec.nominal_hub_T_left.matrix()), T);
  fs << "nominal_hub_T_left" << T;
  fs << "threshold" << spec.threshold;
  fs << "views"
     << "[";
  for (const FixtureImagePair& v : spec.views) {
    fs << "{"
       << "left" << v.left_path << "right" << v.right_path << "lag_deg" << v.pose.lag_deg << "flap_deg"
       << v.pose.flap_deg << "pitch_deg" << v.pose.pitch_deg << "t_mm"
       << std::vector<double>{v.t_mm.x(), v.t_mm.y(), v.t_mm.z()} << "}";
  }
  fs << "]";
}

std::vector<FixtureView> fixture_views_from_images(const FixtureSpec& spec) {
  smart_camera::BlobExtractorConfig config;
  config.threshold = spec.threshold;
  smart_camera::BlobExtractor extractor(config);
  std::vector<FixtureView> views;
  for (const FixtureImagePair& p : spec.views) {
    FixtureView v;
    v.name = p.left_path + " + " + p.right_path;
    v.pose = p.pose;
    v.t_mm = p.t_mm;
    for (const auto& [file, blobs] : {std::pair{&p.left_path, &v.left}, std::pair{&p.right_path, &v.right}}) {
      const cv::Mat image = cv::imread(*file, cv::IMREAD_GRAYSCALE);
      if (image.empty()) throw std::runtime_error(*file + ": cannot read the image (fixture " + spec.path + ")");
      *blobs = simulation::camera_blobs(image, extractor).blobs;
    }
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace rsms::calibration
