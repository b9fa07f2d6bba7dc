#include "simulation/rotor_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rsms::simulation {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double rpm_to_rad_s(double rpm) { return rpm * kTwoPi / 60.0; }
double seconds(std::chrono::nanoseconds t) { return static_cast<double>(t.count()) * 1e-9; }
}  // namespace

double HarmonicMotion::at(double psi) const {
  return mean_deg + c1_deg * std::cos(psi) + s1_deg * std::sin(psi) + c2_deg * std::cos(2 * psi) +
         s2_deg * std::sin(2 * psi);
}

BladePose blade_pose_at(const BladeMotion& m, double psi) {
  BladePose p;
  p.lag_deg = m.lag.at(psi);
  p.flap_deg = m.flap.at(psi);
  p.pitch_deg = m.pitch.at(psi);
  p.t_mm = m.t_mean_mm + Eigen::Vector3d(0.0, 0.0, m.t_1rev_mm * std::cos(psi));
  return p;
}

RotorSpeedProfile::RotorSpeedProfile(double rpm) {
  if (!(rpm > 0.0)) throw std::invalid_argument("rotor speed must be positive (got " + std::to_string(rpm) + " rpm)");
  points_.push_back({0.0, rpm_to_rad_s(rpm), 0.0});
}

RotorSpeedProfile& RotorSpeedProfile::then(std::chrono::nanoseconds t, double rpm) {
  const double ts = seconds(t);
  if (!(rpm > 0.0)) throw std::invalid_argument("rotor speed must be positive (got " + std::to_string(rpm) + " rpm)");
  if (!(ts > points_.back().t_s)) throw std::invalid_argument("speed breakpoints must be in increasing time");
  const Breakpoint& last = points_.back();
  const double omega = rpm_to_rad_s(rpm);
  // Trapezoid: the speed is linear between breakpoints, so the azimuth gained is exact.
  points_.push_back({ts, omega, last.psi_rad + 0.5 * (last.omega_rad_s + omega) * (ts - last.t_s)});
  return *this;
}

double RotorSpeedProfile::rpm_at(std::chrono::nanoseconds t) const {
  const double ts = seconds(t);
  if (ts <= points_.front().t_s) return points_.front().omega_rad_s * 60.0 / kTwoPi;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const auto& a = points_[i];
    const auto& b = points_[i + 1];
    if (ts < b.t_s)
      return (a.omega_rad_s + (b.omega_rad_s - a.omega_rad_s) * (ts - a.t_s) / (b.t_s - a.t_s)) * 60.0 / kTwoPi;
  }
  return points_.back().omega_rad_s * 60.0 / kTwoPi;
}

double RotorSpeedProfile::azimuth_rad(std::chrono::nanoseconds t) const {
  const double ts = seconds(t);
  if (ts <= points_.front().t_s) return points_.front().omega_rad_s * ts;
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const auto& a = points_[i];
    const auto& b = points_[i + 1];
    if (ts < b.t_s) {
      const double dt = ts - a.t_s;
      const double alpha = (b.omega_rad_s - a.omega_rad_s) / (b.t_s - a.t_s);
      return a.psi_rad + a.omega_rad_s * dt + 0.5 * alpha * dt * dt;
    }
  }
  const auto& z = points_.back();
  return z.psi_rad + z.omega_rad_s * (ts - z.t_s);
}

std::chrono::nanoseconds RotorSpeedProfile::time_at_azimuth(double psi) const {
  if (psi < 0.0) throw std::invalid_argument("azimuth must be >= 0");
  auto to_ns = [](double s) { return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(s * 1e9))); };
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const auto& a = points_[i];
    const auto& b = points_[i + 1];
    if (psi < b.psi_rad) {
      const double alpha = (b.omega_rad_s - a.omega_rad_s) / (b.t_s - a.t_s);
      const double dpsi = psi - a.psi_rad;
      // Solve a.omega dt + alpha dt^2 / 2 = dpsi for the root in [0, b.t - a.t] (stable form).
      const double dt =
          std::abs(alpha) < 1e-12
              ? dpsi / a.omega_rad_s
              : 2.0 * dpsi / (a.omega_rad_s + std::sqrt(a.omega_rad_s * a.omega_rad_s + 2.0 * alpha * dpsi));
      return to_ns(a.t_s + dt);
    }
  }
  const auto& z = points_.back();
  return to_ns(z.t_s + (psi - z.psi_rad) / z.omega_rad_s);
}

std::vector<std::chrono::nanoseconds> RotorSpeedProfile::pulses_between(std::chrono::nanoseconds from,
                                                                        std::chrono::nanoseconds to) const {
  std::vector<std::chrono::nanoseconds> pulses;
  auto n = static_cast<long long>(std::floor(std::max(0.0, azimuth_rad(from)) / kTwoPi)) + 1;
  for (;; ++n) {
    const auto t = time_at_azimuth(kTwoPi * static_cast<double>(n));
    if (t >= to) break;
    if (t >= from) pulses.push_back(t);
  }
  return pulses;
}

}  // namespace rsms::simulation
