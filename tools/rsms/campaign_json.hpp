#pragma once
// The per-case JSON fields both accuracy modes write (rsms accuracy --mode centroids | images).
#include <array>
#include <string>
#include <utility>

#include "components/estimation/sample_estimator.hpp"
#include "simulation/table3_poses.hpp"
#include "tools/json/json.hpp"

namespace rsms::cli {

// "case", "pose_deg", "status", "disks_used", "dropped", "residual_mm", "error_deg", "ideal_error_deg" (the
// given value: an angles object or null), "sigma_deg"; the caller adds its mode's fields.
inline json::Json case_fields(const simulation::Table3Pose& pose, const estimation::SampleEstimate& e,
                              const std::array<double, 3>& error_deg, json::Json ideal_error_deg) {
  return json::Json{{"case", pose.case_number},
                    {"pose_deg", json::angles(pose.lag_deg, pose.flap_deg, pose.pitch_deg)},
                    {"status", estimation::to_string(e.status)},
                    {"disks_used", e.disks_used},
                    {"dropped", e.dropped ? std::string(1, e.dropped) : std::string()},
                    {"residual_mm", e.residual_mm},
                    {"error_deg", json::angles(error_deg[0], error_deg[1], error_deg[2])},
                    {"ideal_error_deg", std::move(ideal_error_deg)},
                    {"sigma_deg", json::angles(e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg)}};
}

// The summary fields both accuracy modes write ("cases" ... "ideal_max_abs_error_deg"); the image mode adds its
// own after them. `Summary`: simulation::CampaignSummary or simulation::ImageCampaignSummary.
template <class Summary>
json::Json summary_fields(const Summary& s) {
  auto a = [](const std::array<double, 3>& v) { return json::angles(v[0], v[1], v[2]); };
  return json::Json{{"cases", s.cases},
                    {"valid", s.valid},
                    {"recovered", s.recovered},
                    {"invalid", s.invalid},
                    {"wrong", s.wrong},
                    {"max_abs_error_deg", a(s.max_abs_error_deg)},
                    {"mean_error_deg", a(s.mean_error_deg)},
                    {"ideal_max_abs_error_deg", a(s.ideal_max_abs_error_deg)}};
}

}  // namespace rsms::cli
