#include "simulation/image_sensor.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace rsms::simulation {

cv::Mat expose_to_8bit(const cv::Mat& signal_dn, const SensorOptions& options) {
  if (signal_dn.type() != CV_32FC1) throw std::invalid_argument("expose_to_8bit: signal is not CV_32FC1");
  cv::Mat blurred;
  if (options.psf_sigma_px > 0.0) {
    cv::GaussianBlur(signal_dn, blurred, cv::Size(0, 0), options.psf_sigma_px, options.psf_sigma_px,
                     cv::BORDER_REPLICATE);
  } else {
    blurred = signal_dn.clone();
  }
  if (options.read_noise_dn > 0.0 || options.dn_per_electron > 0.0) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<float> unit(0.0F, 1.0F);
    const float read = static_cast<float>(options.read_noise_dn);
    const float gain = static_cast<float>(options.dn_per_electron);
    for (int r = 0; r < blurred.rows; ++r) {
      float* row = blurred.ptr<float>(r);
      for (int c = 0; c < blurred.cols; ++c) {
        const float s = std::max(row[c], 0.0F);
        row[c] += unit(rng) * std::sqrt(read * read + gain * s);
      }
    }
  }
  cv::Mat out;
  blurred.convertTo(out, CV_8UC1);  // rounds to nearest and saturates to 0..255
  return out;
}

}  // namespace rsms::simulation
