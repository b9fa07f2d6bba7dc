#include "tools/recording/text_format.hpp"

#include "tools/rsms/json_writer.hpp"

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

// JSON text: the one writer of the rsms commands (tools/rsms/json_writer.hpp).
std::string json_number(double value) { return cli::json::number(value); }
std::string json_string(std::string_view value) { return cli::json::string(value); }

}  // namespace rsms::recording
