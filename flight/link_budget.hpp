#pragma once
// The link budget of a serial link: can its baud rate carry one frame per trigger at the highest trigger rate?
// Why at load: a link that cannot carry the rate does not fail loudly, it falls behind; frames queue in the camera
// and arrive later each trigger until the assembler's deadline turns them into MISSING records (ARCHITECTURE §6:
// where a link's baud rate cannot carry the rate, a refused configuration with the numbers). Pure functions.
//
// On an 8N1 line a byte takes 10 bit times (start, 8 data, stop). The camera link's frame is 8 + 6 n + 5 bytes for
// n blobs (components/acquisition/docs/camera-link-icd.md: 3 bytes sync and length, 8 of header, 6 per blob, 2 of
// CRC); the trigger-unit link's is 25 (trigger-link-icd.md). So an 8-blob camera frame (61 bytes) at 35 Hz needs
// 21,350 bit/s and at 263 Hz 160,430 bit/s, more than a 115200-baud line carries.
#include <cstddef>
#include <string>

namespace rsms::deployment {

inline constexpr double kBitsPerByte = 10.0;  // 8N1

// Triggers per second at `rpm` with `triggers_per_rev` per revolution.
double trigger_rate_hz(double rpm, int triggers_per_rev) noexcept;

// One link at one trigger rate: what it must carry and what it can.
struct LinkLoad {
  std::size_t frame_bytes = 0;  // one frame per trigger
  double trigger_rate_hz = 0.0;
  double needed_bit_rate = 0.0;  // frame_bytes x kBitsPerByte x trigger_rate_hz, bit/s
  unsigned baud = 0;
  // The share of the line the frames take (needed / baud); above 1 the link falls behind.
  double load_fraction() const noexcept { return baud == 0 ? 0.0 : needed_bit_rate / baud; }
  // True when the frames take at most `max_load_fraction` of the line.
  bool fits(double max_load_fraction = 1.0) const noexcept { return load_fraction() <= max_load_fraction; }
};

// A camera link sending frames of `blobs_per_frame` blobs (the camera's configured most).
LinkLoad camera_link_load(std::size_t blobs_per_frame, double trigger_rate_hz, unsigned baud) noexcept;
// The trigger-unit link (one 25-byte report per trigger).
LinkLoad trigger_link_load(double trigger_rate_hz, unsigned baud) noexcept;

// The trigger rate at which frames of `frame_bytes` fill a `baud` line: baud / (frame_bytes x 10), Hz.
double saturation_rate_hz(std::size_t frame_bytes, unsigned baud) noexcept;

// "61-byte frames x 10 bits x 263.3 Hz = 160430 bit/s" (for refusals and --check-config).
std::string describe(const LinkLoad& load);

}  // namespace rsms::deployment
