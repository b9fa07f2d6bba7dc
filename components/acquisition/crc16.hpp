#pragma once
// CRC-16/IBM-3740 (a.k.a. CRC-16/CCITT-FALSE): polynomial 0x1021, initial value 0xFFFF, input and output not
// reflected, no final XOR. Check value over the ASCII bytes "123456789": 0x29B1.
// Why this variant: it is the one the camera link ICD names (docs/camera-link-icd.md §5); XMODEM (init 0)
// differs only by the initial value and would silently disagree, so the check value is pinned by a test.
#include <cstddef>
#include <cstdint>
#include <span>

namespace rsms::acquisition {

inline constexpr std::uint16_t kCrc16Init = 0xFFFF;
inline constexpr std::uint16_t kCrc16CheckValue = 0x29B1;

// Continues a CRC over `bytes` from `crc` (pass kCrc16Init to start).
std::uint16_t crc16_ibm3740_update(std::uint16_t crc, std::span<const std::byte> bytes) noexcept;

// The CRC of `bytes` alone.
inline std::uint16_t crc16_ibm3740(std::span<const std::byte> bytes) noexcept {
  return crc16_ibm3740_update(kCrc16Init, bytes);
}

}  // namespace rsms::acquisition
