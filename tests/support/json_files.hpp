#pragma once
// JSON summaries and reports read back as values (nlohmann-json), so that a test reads a key by its path with
// typed access (`j.at("summary").at("cases").get<int>()`): a missing key or a value of the wrong type fails the
// test naming the key, where a text search could have matched another key of the same name.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/text_files.hpp"

namespace rsms::test {

// `text` as JSON; when it is not JSON, a test failure naming `what` with the start of the text, and null.
inline nlohmann::json parse_json(const std::string& text, const std::string& what = "text") {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    ADD_FAILURE() << what << " is not JSON: " << text.substr(0, 400);
    return nullptr;
  }
  return j;
}

// The file at `path` as JSON (see parse_json; a file that cannot be read is "" and fails the same way).
inline nlohmann::json read_json_file(const std::string& path) { return parse_json(read_text_file(path), path); }

}  // namespace rsms::test
