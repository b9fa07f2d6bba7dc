#pragma once
// The per-case JSON fields both accuracy modes write (rsms accuracy --mode centroids | images).
#include <array>
#include <string>

#include "components/estimation/sample_estimator.hpp"
#include "simulation/table3_poses.hpp"
#include "tools/rsms/json_writer.hpp"

namespace rsms::cli {

// "case", "pose_deg", "status", "disks_used", "dropped", "residual_mm", "error_deg", "ideal_error_deg" (the
// given JSON value: an angles object or null), "sigma_deg", without braces.
inline std::string case_fields(const simulation::Table3Pose& pose, const estimation::SampleEstimate& e,
                               const std::array<double, 3>& error_deg, const std::string& ideal_error_json) {
  return "\"case\": " + std::to_string(pose.case_number) +
         ", \"pose_deg\": " + json::angles(pose.lag_deg, pose.flap_deg, pose.pitch_deg) +
         ", \"status\": " + json::string(estimation::to_string(e.status)) +
         ", \"disks_used\": " + std::to_string(e.disks_used) +
         ", \"dropped\": " + json::string(e.dropped ? std::string(1, e.dropped) : "") +
         ", \"residual_mm\": " + json::number(e.residual_mm) +
         ", \"error_deg\": " + json::angles(error_deg[0], error_deg[1], error_deg[2]) +
         ", \"ideal_error_deg\": " + ideal_error_json +
         ", \"sigma_deg\": " + json::angles(e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg);
}

}  // namespace rsms::cli
