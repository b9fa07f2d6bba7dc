#pragma once
// Inputs on which OpenCV 4.6's FileStorage parser (Debian 12's libopencv-core406) never returns, in its own
// code, before any of ours runs: a NUL byte (it scans lines as C strings), or a YAML document marker "---"
// anywhere but on a line of its own (e.g. "%YAML:1.\n---Y:1\n,---\n"). fuzz/known-hangs/ holds the minimised
// inputs; fuzz/README.md says what RSMS does about them. The loader fuzzers skip such inputs (they return -1,
// so libFuzzer does not keep them), because a time-out there would stop every run at the same OpenCV bug and
// hide whatever else the run could find in our code.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace rsms::fuzz {

inline bool opencv_known_hang(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (text.find('\0') != std::string_view::npos) return true;
  for (std::size_t at = text.find("---"); at != std::string_view::npos; at = text.find("---", at + 1)) {
    const bool line_start = at == 0 || text[at - 1] == '\n';
    const std::size_t end = at + 3;
    const bool line_end =
        end == size || text[end] == '\n' || (text[end] == '\r' && end + 1 < size && text[end + 1] == '\n');
    if (!line_start || !line_end) return true;
  }
  return false;
}

}  // namespace rsms::fuzz
