#pragma once
// The paper's sunlight positions (§5.1.4) at centroid level, for the real-time virtual rig (ground side). The
// image renderer (image_renderer.hpp) draws sunlight into images; rendering is far too slow for a rig at 35 Hz,
// so the fault campaign applies what each position does to the blobs a camera reports. The light is fixed
// beside the rotor while the stereo pair turns with the hub, so what a camera sees depends on the azimuth:
//  - lower (pointing at the right camera): once per revolution, while the azimuth is within the camera's field
//    of view of the light, the sun's saturated core (radius kSunCoreRadiusPx) sweeps across the image; every
//    disk it covers merges into one saturated blob and the camera raises its overexposure flag. The paper lost
//    one datum per revolution there. The light's azimuth is 1.5 deg past trigger k = 4's (psi0 = 0, N = 7), so
//    that trigger sees the core on the target every revolution and the neighbours (51.4 deg away) see nothing.
//  - middle: a ghost reflection of the light (lens flare, a blob of a disk's size) at a random place in the
//    right image, in one frame in kMiddleGhostRate; on a disk it merges with it and pulls its centroid. The rate
//    is the paper's observed loss (one datum in 1,000): the model's damage rate, not a result.
//  - upper (pointing at the target): the sun adds a smooth shading to the target; every disk's centroid moves
//    by kUpperBiasPx along the image x axis and no blob is lost. The paper saw no loss.
// What is tested with these is the system's answer: every damaged frame is either recovered correctly or
// ends as an INVALID or MISSING record with its reason; no wrong angle is marked usable.
#include <cstdint>
#include <string>

#include "components/acquisition/frame_codec.hpp"
#include "components/estimation/stereo_model.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/image_renderer.hpp"

namespace rsms::simulation {

inline constexpr double kSunLowerAzimuthDeg = 360.0 * 4.0 / 7.0 + 1.5;
inline constexpr double kSunCoreRadiusPx = 22.0;  // the renderer's sun_lower_core_radius_px
inline constexpr double kMiddleGhostRate = 1e-3;
inline constexpr double kUpperBiasPx = 0.05;

struct SunEffect {
  bool in_view = false;     // the light's core or ghost is in this image
  int disks_covered = 0;    // disks merged into the sun's blob
  std::uint8_t flags = 0;   // frame flags to add (acquisition::kFlagOverexposed)
  std::string description;  // "" when nothing changed
};

// Applies `sun` to the blobs of camera `camera_id` (0 left, 1 right) at the rotor's true azimuth `psi_deg`.
// `seed` draws the middle position's ghost (a function of the trigger's seq no: both runs alike).
SunEffect apply_sun(SunPosition sun, double psi_deg, int camera_id, const estimation::StereoModel& cameras,
                    std::uint64_t seed, CameraBlobs& blobs);

}  // namespace rsms::simulation
