// CRC-16/IBM-3740: the check value pins the variant (XMODEM, init 0, gives 0x31C3 and must not match).
#include "components/acquisition/crc16.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::acquisition::crc16_ibm3740;
using rsms::acquisition::crc16_ibm3740_update;

std::span<const std::byte> bytes_of(std::string_view s) { return std::as_bytes(std::span(s.data(), s.size())); }

TEST(Crc16, CheckValueOver123456789Is0x29B1) {
  RSMS_VERIFIES("LLR-ACQ-002");
  EXPECT_EQ(crc16_ibm3740(bytes_of("123456789")), 0x29B1);
  EXPECT_EQ(rsms::acquisition::kCrc16CheckValue, 0x29B1);
  EXPECT_NE(crc16_ibm3740(bytes_of("123456789")), 0x31C3);  // XMODEM
}

TEST(Crc16, EmptyInputGivesInitialValue) {
  RSMS_VERIFIES("LLR-ACQ-002");
  EXPECT_EQ(crc16_ibm3740({}), 0xFFFF);
}

TEST(Crc16, IncrementalUpdateEqualsOneShotForEverySplit) {
  RSMS_VERIFIES("LLR-ACQ-002");
  const std::string_view text = "The quick brown fox jumps over the lazy dog";
  const std::uint16_t whole = crc16_ibm3740(bytes_of(text));
  for (std::size_t split = 0; split <= text.size(); ++split) {
    const std::uint16_t first = crc16_ibm3740(bytes_of(text.substr(0, split)));
    EXPECT_EQ(crc16_ibm3740_update(first, bytes_of(text.substr(split))), whole) << "split at " << split;
  }
}

TEST(Crc16, MatchesBitwiseReferenceOnAllSingleBytes) {
  RSMS_VERIFIES("LLR-ACQ-002");
  for (unsigned b = 0; b < 256; ++b) {
    std::uint16_t ref = 0xFFFF;
    ref ^= static_cast<std::uint16_t>(b << 8);
    for (int bit = 0; bit < 8; ++bit) ref = static_cast<std::uint16_t>((ref & 0x8000) ? (ref << 1) ^ 0x1021 : ref << 1);
    const std::array<std::byte, 1> one{std::byte(b)};
    EXPECT_EQ(crc16_ibm3740(one), ref) << "byte " << b;
  }
}

}  // namespace
