#pragma once
// The sensor end of the renderers: the lens point-spread function, shot and read noise, quantisation to
// 8 bits. Ground-side. Input is the noiseless signal in digital numbers (DN, CV_32F, one channel).
#include <opencv2/core.hpp>

#include <cstdint>

namespace rsms::simulation {

struct SensorOptions {
  // Lens point-spread function as a Gaussian, 1-sigma in pixels (0: none). 0.5 px is a good small-format
  // lens at f/4-f/8 (diffraction plus aberrations spread an edge over about 2 px).
  double psf_sigma_px = 0.5;
  // Read noise, 1-sigma in DN (0: none).
  double read_noise_dn = 1.5;
  // Conversion gain in DN per photo-electron; shot noise is sigma = sqrt(signal_dn * dn_per_electron) DN
  // (0: none). 0.022 DN/e- puts the white of the target (220 DN) at 10000 e-, shot sigma 2.2 DN.
  double dn_per_electron = 0.022;
  std::uint64_t seed = 1;  // the noise is a function of the seed only
};

// Blurs by the PSF, adds the noise, rounds and clamps to 0..255 (CV_8UC1). Precondition: signal_dn is CV_32FC1.
cv::Mat expose_to_8bit(const cv::Mat& signal_dn, const SensorOptions& options);

}  // namespace rsms::simulation
