#pragma once
// The YAML RSMS's configuration files are written in (what OpenCV's FileStorage writes, and the hand-written files
// of the docs), checked before OpenCV's parser sees a byte of a file.
// Why: Debian 12's OpenCV 4.6 parser never returns on some damaged files and crashes on others (fuzz/README.md,
// LLR-BLD-007), and every loader goes through it: without this check a damaged file would hang or kill a process
// at start instead of being refused with its line. The subset is small enough to check line by line, and wide
// enough for every file the project reads or writes:
//   - the first line is "%YAML:1.0" (or "%YAML 1.0"), the second may be "---"; there is no other document marker;
//   - printable ASCII, with UTF-8 only inside comments and double-quoted strings; no tab, no NUL; LF or CRLF;
//   - every other line is blank, a comment, `key: value` or `key:` after spaces and at most one "- " list entry,
//     a "- value" entry, or continues a [ ] or { } flow collection opened above;
//   - the indentation follows the structure: the first key at column 1, a line at the indentation of an open
//     level and of its kind (keys among keys, entries among entries), deeper only under `key:`, a lone "-" or
//     !!opencv-matrix (OpenCV's parser never returns on some files whose indentation does not);
//   - a key is an identifier; a value is a plain scalar (letters, digits, spaces and _ . + - / ( ) =), a
//     double-quoted string closed on its line (escapes \" and \\), the tag !!opencv-matrix, or a flow
//     collection (at most 8 deep, closed before the end of the file);
//   - at most 1 MiB, lines of at most 4096 bytes, indentation of at most 64 spaces.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rsms::estimation {

inline constexpr std::size_t kMaxYamlFileBytes = 1 << 20;

struct YamlSubsetViolation {
  int line = 0;          // 1-based
  int column = 0;        // 1-based, in bytes
  std::string problem;   // what is there, e.g. "a tab"
  std::string expected;  // what the subset allows there, e.g. "spaces"
};

// The first place where `text` leaves the subset, or nothing when all of it is inside.
std::optional<YamlSubsetViolation> find_yaml_subset_violation(std::string_view text);

}  // namespace rsms::estimation
