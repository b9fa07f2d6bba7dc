#include "components/estimation/calibration_file.hpp"

#include <Eigen/LU>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "components/estimation/file_storage_writer.hpp"
#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::estimation {
namespace {

using config::ConfigError;
using config::format_number;

void check_image_side(const std::string& file, const char* key, int value) {
  if (value < kMinImageSidePx || value > kMaxImageSidePx) {
    throw ConfigError(file, key, "is out of range", std::to_string(value),
                      std::to_string(kMinImageSidePx) + ".." + std::to_string(kMaxImageSidePx) + " px");
  }
}

// Radial part of the distortion must be monotonic out to the farthest image corner, otherwise two rays map
// to one pixel and undistortion is ambiguous. Tangential terms are a small correction and are ignored here.
void check_distortion(const std::string& file, const std::string& key, const CameraIntrinsics& cam, int width,
                      int height) {
  const double k1 = cam.D(0), k2 = cam.D(1), k3 = cam.D(4);
  double corner_rd = 0.0;
  for (const double u : {0.0, width - 1.0}) {
    for (const double v : {0.0, height - 1.0}) {
      corner_rd = std::max(corner_rd, std::hypot((u - cam.K(0, 2)) / cam.K(0, 0), (v - cam.K(1, 2)) / cam.K(1, 1)));
    }
  }
  constexpr double kStep = 1e-3;
  for (double r = 0.0; r < 10.0; r += kStep) {
    const double r2 = r * r;
    const double rd = r * (1.0 + r2 * (k1 + r2 * (k2 + r2 * k3)));
    if (rd >= corner_rd) return;
    const double slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + 7.0 * k3 * r2));
    if (slope <= 0.0) {
      throw ConfigError(file, key, "folds over inside the image",
                        "d r_d / d r = " + format_number(slope) + " at r = " + format_number(r),
                        "> 0 up to the image corner (r_d = " + format_number(corner_rd) + ")");
    }
  }
  throw ConfigError(file, key, "never reaches the image corner", "", "r_d = " + format_number(corner_rd));
}

void check_intrinsics(const std::string& file, const std::string& K_key, const std::string& D_key,
                      const CameraIntrinsics& cam, int width, int height) {
  if (!cam.K.allFinite()) throw ConfigError(file, K_key, "is not finite", "", "finite numbers");
  if (!cam.D.allFinite()) throw ConfigError(file, D_key, "is not finite", "", "finite numbers");
  const std::string focal_bound = "0 < f <= " + format_number(kMaxFocalPx) + " px";
  if (!(cam.K(0, 0) > 0.0) || cam.K(0, 0) > kMaxFocalPx) {
    throw ConfigError(file, K_key, "has a bad focal length", "fx = " + format_number(cam.K(0, 0)), focal_bound);
  }
  if (!(cam.K(1, 1) > 0.0) || cam.K(1, 1) > kMaxFocalPx) {
    throw ConfigError(file, K_key, "has a bad focal length", "fy = " + format_number(cam.K(1, 1)), focal_bound);
  }
  // The model is OpenCV's projectPoints model: no skew, last row 0 0 1.
  const double structure = std::max({std::abs(cam.K(0, 1)), std::abs(cam.K(1, 0)), std::abs(cam.K(2, 0)),
                                     std::abs(cam.K(2, 1)), std::abs(cam.K(2, 2) - 1.0)});
  if (structure > 1e-12) {
    throw ConfigError(file, K_key, "is not a camera matrix without skew", "max deviation = " + format_number(structure),
                      "[fx 0 cx; 0 fy cy; 0 0 1]");
  }
  if (cam.K(0, 2) < 0.0 || cam.K(0, 2) > width - 1.0) {
    throw ConfigError(file, K_key, "has its principal point outside the image", "cx = " + format_number(cam.K(0, 2)),
                      "0.." + std::to_string(width - 1) + " px");
  }
  if (cam.K(1, 2) < 0.0 || cam.K(1, 2) > height - 1.0) {
    throw ConfigError(file, K_key, "has its principal point outside the image", "cy = " + format_number(cam.K(1, 2)),
                      "0.." + std::to_string(height - 1) + " px");
  }
  check_distortion(file, D_key, cam, width, height);
}

void check_transform(const std::string& file, const std::string& key, const Eigen::Matrix4d& T,
                     double min_translation) {
  if (!T.allFinite()) throw ConfigError(file, key, "is not finite", "", "finite numbers");
  const double last_row = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (last_row > kHomogeneousRowTolerance) {
    throw ConfigError(file, key, "is not homogeneous", "last row deviates by " + format_number(last_row), "0 0 0 1");
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double det = R.determinant();
  const std::string tol = format_number(kRotationTolerance);
  if (std::abs(det - 1.0) > kRotationTolerance) {
    throw ConfigError(file, key, "is not a rotation", "det = " + format_number(det), "1 +/- " + tol);
  }
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > kRotationTolerance) {
    throw ConfigError(file, key, "is not a rotation", "max |R^T R - I| = " + format_number(ortho), "<= " + tol);
  }
  const double t = T.topRightCorner<3, 1>().norm();
  if (t > kMaxTranslationMm || t < min_translation) {
    throw ConfigError(file, key, "has its translation out of range", "|t| = " + format_number(t) + " mm",
                      format_number(min_translation) + ".." + format_number(kMaxTranslationMm) + " mm");
  }
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> read_eigen(const config::YamlFile& file, const char* key) {
  const config::Matrix m = file.read_matrix(key, Rows, Cols);
  Eigen::Matrix<double, Rows, Cols> out;
  for (int r = 0; r < Rows; ++r) {
    for (int c = 0; c < Cols; ++c) out(r, c) = m.at(r, c);
  }
  return out;
}

cv::Mat to_cv(const Eigen::MatrixXd& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

}  // namespace

void validate_stereo_model(const StereoModel& model, std::string_view source) {
  const std::string file(source);
  check_image_side(file, "image_width", model.image_width);
  check_image_side(file, "image_height", model.image_height);
  check_intrinsics(file, "K_left", "D_left", model.left, model.image_width, model.image_height);
  check_intrinsics(file, "K_right", "D_right", model.right, model.image_width, model.image_height);
  check_transform(file, "left_T_right", model.left_T_right.matrix(), kMinBaselineMm);
  check_transform(file, "hub_T_left", model.hub_T_left.matrix(), 0.0);
}

StereoModel load_calibration(const std::string& path) {
  const config::YamlFile file(path);
  file.reject_unknown_keys(
      {"image_width", "image_height", "K_left", "K_right", "D_left", "D_right", "left_T_right", "hub_T_left"});
  StereoModel model;
  model.image_width = file.read_int("image_width");
  model.image_height = file.read_int("image_height");
  model.left.K = read_eigen<3, 3>(file, "K_left");
  model.right.K = read_eigen<3, 3>(file, "K_right");
  model.left.D = read_eigen<1, 5>(file, "D_left").transpose();
  model.right.D = read_eigen<1, 5>(file, "D_right").transpose();
  // Check the raw 4x4 (its last row too) before Isometry3d drops what it does not store.
  Eigen::Matrix4d T = read_eigen<4, 4>(file, "left_T_right");
  check_transform(path, "left_T_right", T, kMinBaselineMm);
  model.left_T_right.matrix() = T;
  T = read_eigen<4, 4>(file, "hub_T_left");
  check_transform(path, "hub_T_left", T, 0.0);
  model.hub_T_left.matrix() = T;
  validate_stereo_model(model, path);
  return model;
}

void save_calibration(const std::string& path, const StereoModel& model) {
  validate_stereo_model(model, path);
  cv::FileStorage fs = open_for_writing(path);
  fs << "image_width" << model.image_width;
  fs << "image_height" << model.image_height;
  fs << "K_left" << to_cv(model.left.K);
  fs << "K_right" << to_cv(model.right.K);
  fs << "D_left" << to_cv(model.left.D.transpose());
  fs << "D_right" << to_cv(model.right.D.transpose());
  fs << "left_T_right" << to_cv(model.left_T_right.matrix());
  fs << "hub_T_left" << to_cv(model.hub_T_left.matrix());
  fs.release();
}

}  // namespace rsms::estimation
