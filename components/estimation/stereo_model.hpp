#pragma once
// The calibrated stereo pair: intrinsics and OpenCV 5-term distortion of each camera, the pair's
// extrinsics and the registration of the left camera in the hub frame (ARCHITECTURE §1 names).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rsms::estimation {

struct CameraIntrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();                      // camera matrix, pixels
  Eigen::Matrix<double, 5, 1> D = Eigen::Matrix<double, 5, 1>::Zero();  // k1 k2 p1 p2 k3 (OpenCV model)
};

struct StereoModel {
  int image_width = 640;   // pixels
  int image_height = 480;  // pixels
  CameraIntrinsics left;
  CameraIntrinsics right;
  Eigen::Isometry3d left_T_right = Eigen::Isometry3d::Identity();  // right-camera coords -> left, mm
  Eigen::Isometry3d hub_T_left = Eigen::Isometry3d::Identity();    // left-camera coords -> hub, mm
};

}  // namespace rsms::estimation
