// Trimmed-flight poses for the monocular tests, from the rotor model (simulation/rotor_model.hpp).
#include "tests/components/matching/monocular_flight_poses.hpp"

#include <numbers>

#include "simulation/rotor_model.hpp"

namespace rsms::test {

std::vector<FlightPose> trimmed_flight_poses(int count) {
  std::vector<FlightPose> out;
  const rsms::simulation::BladeMotion motion;
  for (int i = 0; i < count; ++i) {
    const auto p = rsms::simulation::blade_pose_at(motion, 2.0 * std::numbers::pi * i / count);
    out.push_back({p.lag_deg, p.flap_deg, p.pitch_deg, p.t_mm});
  }
  return out;
}

}  // namespace rsms::test
