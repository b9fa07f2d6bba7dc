#pragma once
// The virtual rig's rotor of B blades (issue 18 item 2): what each blade's stereo system sees. Every blade flies
// the same trimmed-flight harmonics at its own azimuth, blade b at psi + 2 pi b / B (psi: blade 0's azimuth, where
// the one trigger generator places every blade's triggers), plus a dissimilarity: blade 0 out of track (its flap
// higher by track_offset) and out of lag (its lag ahead by lag_offset), the classic single odd blade, which the exact
// B-blade transform sees (x_0 moves by offset / B) and the single-blade estimate cannot. Ground-side wiring
// (tools/run): the options come from `rsms run`'s command line until the rig's parameter table carries them.
#include <string>

#include "simulation/rotor_model.hpp"

namespace rsms::tools {

struct RotorBladesOptions {
  int blades = 1;                 // 1: one blade measured (single-blade estimate); 2..7: every blade measured
  double track_offset_deg = 0.1;  // blade 0's flap above the other blades', deg, within +-kMaxTrackOffsetDeg
  double lag_offset_deg = 0.05;   // blade 0's lag ahead of the other blades', deg, within +-kMaxLagOffsetDeg
};

inline constexpr int kMaxRigBlades = 7;
inline constexpr double kMaxTrackOffsetDeg = 1.0;  // beyond it a blade is out of track for any maintenance manual
inline constexpr double kMaxLagOffsetDeg = 2.0;

// Throws std::invalid_argument naming the option (`--blades`, `--track-offset`, `--lag-offset`), its value and its
// bound.
void validate(const RotorBladesOptions& options);

// 2 pi b / B, rad: blade b's azimuth ahead of blade 0.
double blade_azimuth_offset_rad(int blade, int blades);

// Blade b's motion as a function of blade 0's azimuth psi (the trigger's true azimuth, which the projected blobs are
// computed at): its angles at psi are the rotor's at psi + 2 pi b / B, blade 0's with the offsets. The harmonics are
// turned exactly; the bearing's 1/rev translation (along Z_f, a cosine only in BladeMotion) keeps blade 0's phase:
// it moves the target, not the angles. Throws as validate(), and for b outside 0..B-1.
simulation::BladeMotion blade_motion(const simulation::BladeMotion& rotor, int blade,
                                     const RotorBladesOptions& options);

}  // namespace rsms::tools
