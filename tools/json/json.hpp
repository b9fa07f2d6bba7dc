#pragma once
// JSON for the ground tools' machine-readable output (summaries, reports, bench results), built as values with
// nlohmann-json. Never included by airborne code (ARCHITECTURE §3; certification/tools/check_layering.py).
//   - Json keeps keys in the order they are set, so that a file reads as it is written.
//   - Numbers are written with the shortest text that reads back to the same double; NaN and infinities
//     (JSON has neither) are written as null.
//   - Strings are UTF-8; a byte sequence that is not is replaced (U+FFFD) rather than failing the write.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rsms::json {

using Json = nlohmann::ordered_json;

// {"lag": lag, "flap": flap, "pitch": pitch}, in the unit of the values (degrees throughout RSMS).
inline Json angles(double lag, double flap, double pitch) {
  return Json{{"lag", lag}, {"flap", flap}, {"pitch", pitch}};
}

// `v`, or null when there is none.
inline Json number_or_null(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

// The text of `j`: on one line (indent < 0), or with `indent` spaces per level; no trailing newline.
inline std::string to_text(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

}  // namespace rsms::json
