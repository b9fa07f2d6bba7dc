#include "tools/recording/text_format.hpp"

#include <cmath>
#include <cstdio>

namespace rsms::recording {

namespace {
std::string format_with(const char* format, double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}
}  // namespace

std::string format_double(double value) { return format_with("%.17g", value); }
std::string format_float(float value) { return format_with("%.9g", static_cast<double>(value)); }

// Hand-written, not through nlohmann-json (tools/json/json.hpp), although nlohmann builds these columns faster
// (measured, 8 blobs: 1.8 us instead of 4.7 us per column; harmonics 0.96 instead of 1.35 us): it would write
// each float as the double it widens to (123.40000152587891 for 123.4f) where the recording keeps 9 digits
// (format_float), and at 35 rows/s the 3 us are 0.01 % of a core.
std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  return format_double(value);
}

std::string json_string(std::string_view value) {
  std::string out = "\"";
  for (const char c : value) {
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
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace rsms::recording
