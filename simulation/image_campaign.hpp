#pragma once
// The image-level accuracy campaign (issue 4 item 5; the paper's §5.2 on the robot rig, Table 4, Figure
// 14): the 40 poses of Table 3 rendered by the virtual rig (the strobe's non-uniform light, noise, vibration
// jitter, optionally sunlight), each image through the smart-camera model and the camera link
// (camera_blobs.hpp), the pair through the full sample estimator with the calibration GIVEN (normally the one
// the rig estimated from its own rendered chessboard and fixture views, not the truth). Ground side.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/sample_estimator.hpp"
#include "components/smart_camera/blob_extractor.hpp"
#include "simulation/image_renderer.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

struct ImageCampaignOptions {
  estimation::Pattern pattern = estimation::Pattern::C;
  SunPosition sun = SunPosition::kNone;
  std::uint64_t seed = 1;                    // case i renders frame i of this seed
  bool noise = true;                         // the renderer's sensor noise
  bool jitter = true;                        // the renderer's vibration jitter of the pair
  smart_camera::BlobExtractorConfig camera;  // the smart cameras' firmware settings
  // A blob is the image of a disk when it lies within this distance of the disk's true projected centre, px.
  double blob_match_px = 2.0;
};

struct ImageCaseResult {
  Table3Pose pose;
  estimation::SampleEstimate estimate;
  std::array<double, 3> error_deg{};  // estimate - truth: lag, flap, pitch (0 when INVALID)
  // The ideal pipeline on the same blobs (true labels, linear triangulation with the same calibration, SVD
  // fit): what the centroids alone allow. NaN when a disk has no blob in an image.
  std::array<double, 3> ideal_error_deg{};
  bool wrong = false;  // an output not marked INVALID with an error above kWrongThresholdDeg
  // The blobs the estimator was given (within its area bounds) were not exactly the eight disks in each image:
  // the paper's "wrong blob detection" before recovery.
  bool raw_blobs_wrong = false;
  std::string blob_problem;    // e.g. "left: disk C missing; right: 1 blob that is no disk"
  std::array<int, 2> blobs{};  // blobs each camera sent
  std::array<std::uint8_t, 2> flags{};
};

struct ImageCampaignSummary {
  int cases = 0, valid = 0, recovered = 0, invalid = 0, wrong = 0;
  std::array<double, 3> max_abs_error_deg{};  // over outputs not marked INVALID
  std::array<double, 3> min_abs_error_deg{};
  std::array<double, 3> mean_error_deg{};
  std::array<double, 3> ideal_max_abs_error_deg{};  // over cases where every disk has a blob
  int raw_blobs_wrong = 0;                          // Table 4: cases with wrongly detected blobs before recovery
  int wrong_blobs_after_recovery = 0;               // of those, cases still INVALID or wrong after 7-of-8 recovery
};

struct ImageCampaignResult {
  std::vector<ImageCaseResult> cases;
  ImageCampaignSummary summary;
};

// `calibration`: what the estimator measures with. The images come from the rig's true model.
ImageCampaignResult run_image_campaign(const VirtualInstallation& rig, const estimation::StereoModel& calibration,
                                       const ImageCampaignOptions& options,
                                       const estimation::EstimatorParameters& params = {});

}  // namespace rsms::simulation
