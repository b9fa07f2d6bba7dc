#pragma once
// 7-of-8 recovery (paper §6.2, HLR-REC-001/002): when the blobs of a stereo sample do not give a consistent
// rigid fit (one disk wrongly detected, a spurious blob, a disk missing), find the one disk set that does,
// drop the bad disk and solve from the rest; or say that no such set is clearly identified.
//
// Hypothesise and verify. Each hypothesis is a labelling (which blob of each image is which disk, or none);
// it is verified by triangulating its disks and fitting the target rigidly (SVD) — the rigid-fit RMS
// residual is the test statistic. Hypotheses, in two stages (the second only when the first decides nothing):
//   A. both images hold 8 blobs and both match: drop each letter in turn (8 hypotheses of 7 disks);
//   B. monocular prediction: from each image that holds 8 blobs which match and whose labels are
//      self-consistent (reprojection RMS of cv::solvePnP's IPPE pose within the gate), predict where every disk must
//      appear in the other image and label its blobs by nearest prediction (a blob farther than the gate from every
//      prediction is spurious; a prediction without a blob is the missing disk); plus, when the other image
//      holds 9 or 10 blobs, every way of removing the extra blobs and matching the remaining 8. An image that
//      holds 9 or 10 blobs itself predicts from each of its 8-blob subsets that matches and passes the same
//      PnP gate (sunlight can add a blob to both images at once: no image is clean then).
// Acceptance criterion (never a confident wrong answer): the lowest-residual hypothesis W is accepted only if
//   (1) its residual is within max_residual_mm, (2) its angles are plausible (|angle| <= max_abs_angle_deg),
//   (3) it uses at least min_disks disks, and (4) every hypothesis whose pose differs from W's (by more than
//   pose_agreement_deg on any angle) has a residual above max_residual_mm AND at least ambiguity_ratio times
//   W's. Hypotheses that agree with W are the same answer; among them the one with most disks is returned.
// Cost, without changing any outcome (docs/matching-and-recovery.md): each blob is undistorted once per sample
// (by the estimator, shared with recovery) and each left/right blob pair triangulated once and shared by the
// hypotheses; a hypothesis is fitted only when a lower bound on its residual does not prove it irrelevant, and
// only the winner is gathered with its points' Jacobians; the IPPE pose is computed by planar_pose_ippe (the
// same pose as cv::solvePnP's, without its allocations; cv::solvePnP where that is not sure), and skipped for
// a labelling whose columns are provably too far from straight lines to pass its gate.
#include <Eigen/Core>

#include <array>
#include <span>
#include <string>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"
#include "components/estimation/triangulator.hpp"
#include "components/estimation/undistorted_blobs.hpp"

namespace rsms::estimation {

struct RecoveryParameters {
  int min_disks = 7;                // fewer usable disks: INVALID
  double max_residual_mm = 0.12;    // rigid-fit RMS residual bound (see docs/matching-and-recovery.md)
  double ambiguity_ratio = 3.0;     // an alternative pose must fit at least this much worse
  double pose_agreement_deg = 0.1;  // hypotheses closer than this on every angle are the same answer
  double prediction_gate_px = 3.0;  // a blob within this of a predicted disk is that disk
  double max_abs_angle_deg = 45.0;  // a pose outside this is not a blade pose (mirrored labelling)
  int max_blobs = 10;               // more blobs than this in an image: INVALID (search too large)
  MatchingMethod matching = MatchingMethod::kSplittingLine;
  TriangulationMethod triangulation = TriangulationMethod::kLinear;
};

// Blob index per disk for each image; -1 where the disk is not used.
struct DiskAssignment {
  std::array<int, kDiskCount> left{-1, -1, -1, -1, -1, -1, -1, -1};
  std::array<int, kDiskCount> right{-1, -1, -1, -1, -1, -1, -1, -1};
};

// A labelling triangulated and fitted. points[i] and p_f0[i] are the used disks, in kDiskLetters order.
struct SolvedAssignment {
  DiskAssignment assignment;
  std::array<TriangulatedPoint, kDiskCount> points{};
  std::array<Eigen::Vector3d, kDiskCount> p_f0{};
  std::array<int, kDiskCount> disk{};  // disk index of points[i]
  int count = 0;                       // disks used
  AttitudeFit fit;                     // fit.valid false when fewer than 3 points triangulate
};

// Triangulates the disks that have a blob in both images and fits them (SVD), from blobs already undistorted
// (undistort_blobs of each image).
SolvedAssignment solve_assignment(const StereoModel& model, const TargetModel& target, const UndistortedBlobs& left,
                                  const UndistortedBlobs& right, const DiskAssignment& assignment,
                                  TriangulationMethod method);

struct RecoveryResult {
  bool recovered = false;
  SolvedAssignment solution;  // meaningful when recovered
  char dropped = '\0';        // the disk not used, '\0' when all eight are (a spurious blob was rejected)
  std::string reason;         // what was found (recovered) or why nothing was (not recovered)
};

// Recovers a sample whose blobs (after area selection) did not give a valid 8-disk fit. uv_*: distorted
// pixels of each image, any order.
RecoveryResult recover_sample(const StereoModel& model, const TargetModel& target, const MatchingLayout& layout,
                              std::span<const Eigen::Vector2d> uv_left, std::span<const Eigen::Vector2d> uv_right,
                              const RecoveryParameters& params);
// The same from blobs already undistorted (undistort_blobs of each image, at most kMaxSelectedBlobs each): the
// same result. For the estimator, which has undistorted them for its eight-disk fit.
RecoveryResult recover_sample(const StereoModel& model, const TargetModel& target, const MatchingLayout& layout,
                              const UndistortedBlobs& left, const UndistortedBlobs& right,
                              const RecoveryParameters& params);

}  // namespace rsms::estimation
