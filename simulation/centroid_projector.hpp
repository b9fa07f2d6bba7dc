#pragma once
// Centroid-level model of the stereo pair: projects the target's disk centres at a blade pose through the
// true camera model (with lens distortion), with Gaussian centroid noise and the blob faults of the
// paper's accuracy tests (§6.2: a disk missing, a disk wrongly detected, a spurious blob). Ground-side.
//
// The centroid of a projected disk is taken as the projection of its centre; the sub-pixel offset between
// the two (perspective of a circle) belongs to the image-level virtual rig (issue 4), not to this model.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/blob.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::simulation {

enum class BlobFault {
  kNone,
  kSpurious,  // one disk displaced to a random wrong place, or one extra blob (chosen by the seed)
  kMissing,   // one disk removed
};

struct ProjectionOptions {
  double noise_sigma_px = 0.0;  // 1-sigma Gaussian centroid noise, per image axis, px
  BlobFault fault = BlobFault::kNone;
  std::uint64_t seed = 1;  // the noise and the fault are a function of the seed only
};

// The blobs one camera reports, with the truth: disk index (kDiskLetters order) of each blob, -1 for a
// spurious blob. The blobs are shuffled (a camera reports them in raster order, not by letter).
struct CameraBlobs {
  std::vector<estimation::Blob> blobs;
  std::vector<int> disk_of_blob;
};

struct SimulatedSample {
  CameraBlobs left;
  CameraBlobs right;
  std::string fault_description;  // "" without a fault, e.g. "right: disk C displaced by 83.1 px"
};

// Projects a point in a camera frame (mm, z > 0) to distorted pixels with OpenCV's 5-term model.
Eigen::Vector2d project_distorted(const estimation::CameraIntrinsics& camera, const Eigen::Vector3d& p_camera);

// R = Rz(lag) * Ry(flap) * Rx(pitch) in degrees (ARCHITECTURE §1), the simulator's own copy of the truth.
Eigen::Matrix3d blade_rotation(double lag_deg, double flap_deg, double pitch_deg);

class CentroidProjector {
 public:
  CentroidProjector(const estimation::StereoModel& truth, const estimation::TargetModel& target);

  // Exact disk-centre projections at p_f = R * p_f0 + t (no noise), kDiskLetters order. Index 0 left, 1 right.
  std::array<std::array<Eigen::Vector2d, estimation::kDiskCount>, 2> project_centres(const Eigen::Matrix3d& R,
                                                                                     const Eigen::Vector3d& t_mm) const;

  // Area in pixels of each projected disk (polygon of the projected rim), kDiskLetters order.
  std::array<std::array<double, estimation::kDiskCount>, 2> project_areas(const Eigen::Matrix3d& R,
                                                                          const Eigen::Vector3d& t_mm) const;

  // The blobs of both cameras at the pose, with noise and fault per `options`.
  SimulatedSample project(const Eigen::Matrix3d& R, const Eigen::Vector3d& t_mm,
                          const ProjectionOptions& options) const;

 private:
  estimation::StereoModel truth_;
  estimation::TargetModel target_;
  Eigen::Isometry3d left_T_hub_;
  Eigen::Isometry3d right_T_hub_;
};

}  // namespace rsms::simulation
