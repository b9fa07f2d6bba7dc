#pragma once
// RSMS_VERIFIES("HLR-ACC-001", "LLR-EST-004"): names the requirements a test verifies.
//
// Why: certification evidence joins requirements to test results by machine. The IDs end up in the gtest
// XML output (RecordProperty "requirements", space separated) and are read from the sources by
// certification/tools/check_requirements.py, which fails on a malformed or unknown ID.
// Use it once at the top of every TEST body.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string_view>

namespace rsms::test {

// Records the IDs as the test's "requirements" property; a malformed ID fails the test at once.
void record_requirements(std::initializer_list<std::string_view> ids);

// True for IDs of the form HLR-XXX-000 or LLR-XXX-000 (2 to 6 capital letters in the middle).
bool is_well_formed_requirement_id(std::string_view id);

}  // namespace rsms::test

#define RSMS_VERIFIES(...) ::rsms::test::record_requirements({__VA_ARGS__})
