#pragma once
// A minimal JSON text writer for the rsms commands' machine-readable output: numbers with round-trip
// precision (non-finite numbers become null), escaped strings. Header-only; no dependency.
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace rsms::cli::json {

inline std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

inline std::string string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// {"lag": a, "flap": b, "pitch": c}
inline std::string angles(double lag, double flap, double pitch) {
  return "{\"lag\": " + number(lag) + ", \"flap\": " + number(flap) + ", \"pitch\": " + number(pitch) + "}";
}

}  // namespace rsms::cli::json
