#pragma once
// Number and string formatting shared by the recorder's JSON columns, summaries and CSV export: doubles with
// 17 significant digits and floats with 9, so that the text reads back to the same bits.
#include <string>
#include <string_view>

namespace rsms::recording {

std::string format_double(double value);  // "nan", "inf", "-inf" for non-finite values
std::string format_float(float value);
// `value` as a JSON string literal, with quotes and escapes.
std::string json_string(std::string_view value);
// A JSON number, or null for NaN and infinities (JSON has neither).
std::string json_number(double value);

}  // namespace rsms::recording
