#pragma once
// RSMS_VERIFIES("HLR-ACC-001", "LLR-EST-004"): names the requirements a test verifies.
//
// Why: certification evidence joins requirements to test results by machine. The IDs end up in the gtest
// XML output (RecordProperty "requirements", space separated) and are read from the sources by
// certification/tools/check_requirements.py, which fails on a malformed or unknown ID.
// Use it once at the top of every TEST body.
//
// RSMS_VERIFIES_INTERFACE_ONLY("LLR-PRC-005"): the same, for a requirement of which this test checks only the
// interface: command-line arguments, help text, usage errors or a DDS profile, not the function the
// requirement asks for. Why: a requirement is PASSED only when at least one of its tests is not such a check
// (certification/docs/README.md, "Verdict of a requirement"), so a usage-error test cannot stand in for the
// test of the behaviour when that one is removed. Not for requirements whose function is the interface (help
// text, exit codes): their tests use RSMS_VERIFIES. The IDs land in the XML property
// "interface_only_requirements"; a test may use both macros, for different IDs.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string_view>

namespace rsms::test {

// Records the IDs as the test's XML property `property` (space separated); a malformed ID fails the test at once.
void record_requirements(std::initializer_list<std::string_view> ids, const char* property = "requirements");

// True for IDs of the form HLR-XXX-000 or LLR-XXX-000 (2 to 6 capital letters in the middle).
bool is_well_formed_requirement_id(std::string_view id);

}  // namespace rsms::test

#define RSMS_VERIFIES(...) ::rsms::test::record_requirements({__VA_ARGS__})
#define RSMS_VERIFIES_INTERFACE_ONLY(...) \
  ::rsms::test::record_requirements({__VA_ARGS__}, "interface_only_requirements")
