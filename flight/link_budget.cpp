#include "flight/link_budget.hpp"

#include <cmath>
#include <cstdio>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_report_codec.hpp"

namespace rsms::deployment {

double trigger_rate_hz(double rpm, int triggers_per_rev) noexcept { return rpm / 60.0 * triggers_per_rev; }

namespace {

LinkLoad load_of(std::size_t frame_bytes, double rate_hz, unsigned baud) noexcept {
  return LinkLoad{frame_bytes, rate_hz, static_cast<double>(frame_bytes) * kBitsPerByte * rate_hz, baud};
}

}  // namespace

LinkLoad camera_link_load(std::size_t blobs_per_frame, double rate_hz, unsigned baud) noexcept {
  return load_of(acquisition::encoded_size(blobs_per_frame), rate_hz, baud);
}

LinkLoad trigger_link_load(double rate_hz, unsigned baud) noexcept {
  return load_of(acquisition::kTriggerFrameBytes, rate_hz, baud);
}

double saturation_rate_hz(std::size_t frame_bytes, unsigned baud) noexcept {
  return frame_bytes == 0 ? 0.0 : baud / (static_cast<double>(frame_bytes) * kBitsPerByte);
}

std::string describe(const LinkLoad& load) {
  char text[160];
  std::snprintf(text, sizeof text, "%zu-byte frames x %g bits x %.4g Hz = %.0f bit/s", load.frame_bytes, kBitsPerByte,
                load.trigger_rate_hz, std::ceil(load.needed_bit_rate));
  return text;
}

}  // namespace rsms::deployment
