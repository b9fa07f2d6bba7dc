#include "components/acquisition/crc16.hpp"

#include <array>

namespace rsms::acquisition {
namespace {

// Slicing-by-2 tables: table[0] is the classic byte table; table[1][b] is table[0][b] advanced by one more
// zero byte. Two bytes per step keep the decoder above 5 M frames/s (LLR-ACQ-017).
constexpr std::array<std::array<std::uint16_t, 256>, 2> make_tables() {
  std::array<std::array<std::uint16_t, 256>, 2> t{};
  for (unsigned b = 0; b < 256; ++b) {
    std::uint16_t crc = static_cast<std::uint16_t>(b << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint16_t>((crc & 0x8000U) != 0 ? (crc << 1) ^ 0x1021U : crc << 1);
    }
    t[0][b] = crc;
  }
  for (unsigned b = 0; b < 256; ++b) {
    t[1][b] = static_cast<std::uint16_t>((t[0][b] << 8) ^ t[0][t[0][b] >> 8]);
  }
  return t;
}

constexpr auto kTables = make_tables();

}  // namespace

std::uint16_t crc16_ibm3740_update(std::uint16_t crc, std::span<const std::byte> bytes) noexcept {
  const std::byte* p = bytes.data();
  std::size_t n = bytes.size();
  while (n >= 2) {
    const unsigned hi = static_cast<unsigned>(crc >> 8) ^ std::to_integer<unsigned>(p[0]);
    const unsigned lo = static_cast<unsigned>(crc & 0xFFU) ^ std::to_integer<unsigned>(p[1]);
    crc = static_cast<std::uint16_t>(kTables[1][hi] ^ kTables[0][lo]);
    p += 2;
    n -= 2;
  }
  if (n == 1) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kTables[0][(crc >> 8) ^ std::to_integer<unsigned>(p[0])]);
  }
  return crc;
}

}  // namespace rsms::acquisition
