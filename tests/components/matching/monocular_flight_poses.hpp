#pragma once
// The virtual rotor's trimmed-flight blade poses (simulation::BladeMotion defaults) at `count` azimuths evenly
// spread over one revolution.
#include <Eigen/Core>

#include <vector>

namespace rsms::test {

struct FlightPose {
  double lag_deg, flap_deg, pitch_deg;
  Eigen::Vector3d t_mm;
};

std::vector<FlightPose> trimmed_flight_poses(int count);

}  // namespace rsms::test
