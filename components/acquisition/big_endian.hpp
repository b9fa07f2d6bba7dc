#pragma once
// Big-endian (network order) fields of the serial links' frames: the camera link (camera-link-icd.md) and the
// trigger-unit link (trigger-link-icd.md) both send their multi-byte fields most significant byte first.
#include <cstddef>
#include <cstdint>

namespace rsms::acquisition::big_endian {

inline unsigned u8(std::byte b) { return std::to_integer<unsigned>(b); }
inline std::uint16_t load16(const std::byte* p) { return static_cast<std::uint16_t>((u8(p[0]) << 8) | u8(p[1])); }
inline std::uint32_t load32(const std::byte* p) {
  return (std::uint32_t{u8(p[0])} << 24) | (std::uint32_t{u8(p[1])} << 16) | (std::uint32_t{u8(p[2])} << 8) |
         std::uint32_t{u8(p[3])};
}
inline void store16(std::byte* p, std::uint16_t v) {
  p[0] = std::byte(v >> 8);
  p[1] = std::byte(v & 0xFF);
}
inline void store32(std::byte* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::byte((v >> (24 - 8 * i)) & 0xFF);
}

}  // namespace rsms::acquisition::big_endian
