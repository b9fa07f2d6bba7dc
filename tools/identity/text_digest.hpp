#pragma once
// The digest that tells two texts apart (FNV-1a 64, 16 hex digits): the identity of the calibration and target
// files a session was made with, as `rsms info` and `rsms view` show it (the same text gives the same digest in
// both). Not a cryptographic hash: it names a file, it does not authenticate one.
#include <cstdint>
#include <cstdio>
#include <string>

namespace rsms::tools {

inline std::string text_digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace rsms::tools
