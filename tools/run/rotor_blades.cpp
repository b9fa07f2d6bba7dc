#include "tools/run/rotor_blades.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rsms::tools {

namespace {

std::string number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// a cos(n (psi + d)) + b sin(n (psi + d)) = (a cos nd + b sin nd) cos n psi + (b cos nd - a sin nd) sin n psi.
void turn(double& c, double& s, double n_delta) {
  const double c0 = c, s0 = s;
  c = c0 * std::cos(n_delta) + s0 * std::sin(n_delta);
  s = s0 * std::cos(n_delta) - c0 * std::sin(n_delta);
}

simulation::HarmonicMotion turned(simulation::HarmonicMotion m, double delta_rad) {
  turn(m.c1_deg, m.s1_deg, delta_rad);
  turn(m.c2_deg, m.s2_deg, 2.0 * delta_rad);
  return m;
}

}  // namespace

void validate(const RotorBladesOptions& o) {
  if (o.blades < 1 || o.blades > kMaxRigBlades)
    throw std::invalid_argument("--blades " + std::to_string(o.blades) + " is out of range (expected 1 or 2.." +
                                std::to_string(kMaxRigBlades) + ")");
  if (!(std::abs(o.track_offset_deg) <= kMaxTrackOffsetDeg))
    throw std::invalid_argument("--track-offset " + number(o.track_offset_deg) + " deg is out of range (expected [-" +
                                number(kMaxTrackOffsetDeg) + ", " + number(kMaxTrackOffsetDeg) + "] deg)");
  if (!(std::abs(o.lag_offset_deg) <= kMaxLagOffsetDeg))
    throw std::invalid_argument("--lag-offset " + number(o.lag_offset_deg) + " deg is out of range (expected [-" +
                                number(kMaxLagOffsetDeg) + ", " + number(kMaxLagOffsetDeg) + "] deg)");
}

double blade_azimuth_offset_rad(int blade, int blades) {
  return 2.0 * std::numbers::pi * static_cast<double>(blade) / static_cast<double>(blades);
}

simulation::BladeMotion blade_motion(const simulation::BladeMotion& rotor, int blade,
                                     const RotorBladesOptions& options) {
  validate(options);
  if (blade < 0 || blade >= options.blades)
    throw std::invalid_argument("blade " + std::to_string(blade) + " is not a blade of a " +
                                std::to_string(options.blades) + "-blade rotor (expected 0.." +
                                std::to_string(options.blades - 1) + ")");
  const double delta = blade_azimuth_offset_rad(blade, options.blades);
  simulation::BladeMotion m = rotor;
  m.flap = turned(rotor.flap, delta);
  m.lag = turned(rotor.lag, delta);
  m.pitch = turned(rotor.pitch, delta);
  if (blade == 0) {
    m.flap.mean_deg += options.track_offset_deg;
    m.lag.mean_deg += options.lag_offset_deg;
  }
  return m;
}

}  // namespace rsms::tools
