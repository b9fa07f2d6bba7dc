#include "tests/support/requirement_tag.hpp"

#include <string>

namespace rsms::test {

bool is_well_formed_requirement_id(std::string_view id) {
  // (HLR|LLR)-[A-Z]{2,6}-[0-9]{3}, the same pattern as certification/tools/check_requirements.py.
  if (!(id.starts_with("HLR-") || id.starts_with("LLR-"))) return false;
  const std::string_view rest = id.substr(4);
  const auto dash = rest.find('-');
  if (dash == std::string_view::npos || dash < 2 || dash > 6 || rest.size() != dash + 4) return false;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const char c = rest[i];
    const bool ok = i < dash ? (c >= 'A' && c <= 'Z') : i == dash ? c == '-' : (c >= '0' && c <= '9');
    if (!ok) return false;
  }
  return true;
}

void record_requirements(std::initializer_list<std::string_view> ids, const char* property) {
  std::string joined;
  for (std::string_view id : ids) {
    if (!is_well_formed_requirement_id(id)) {
      ADD_FAILURE() << "malformed requirement ID '" << id << "' (expected HLR-XXX-000 or LLR-XXX-000)";
    }
    if (!joined.empty()) joined += ' ';
    joined += id;
  }
  if (ids.size() == 0) ADD_FAILURE() << "RSMS_VERIFIES needs at least one requirement ID";
  ::testing::Test::RecordProperty(property, joined);
}

}  // namespace rsms::test
