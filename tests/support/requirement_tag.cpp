#include "tests/support/requirement_tag.hpp"

#include <regex>
#include <string>

namespace rsms::test {

bool is_well_formed_requirement_id(std::string_view id) {
  static const std::regex pattern("(HLR|LLR)-[A-Z]{2,6}-[0-9]{3}");
  return std::regex_match(id.begin(), id.end(), pattern);
}

void record_requirements(std::initializer_list<std::string_view> ids) {
  std::string joined;
  for (std::string_view id : ids) {
    if (!is_well_formed_requirement_id(id)) {
      ADD_FAILURE() << "malformed requirement ID '" << id << "' (expected HLR-XXX-000 or LLR-XXX-000)";
    }
    if (!joined.empty()) joined += ' ';
    joined += id;
  }
  if (ids.size() == 0) ADD_FAILURE() << "RSMS_VERIFIES needs at least one requirement ID";
  ::testing::Test::RecordProperty("requirements", joined);
}

}  // namespace rsms::test
