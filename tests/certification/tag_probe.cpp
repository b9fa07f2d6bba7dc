// A tiny gtest program run by requirement_tag_test.cpp: it shows what RSMS_VERIFIES puts into the gtest XML.
// Not registered with CTest by itself (one of its tests fails on purpose when RSMS_PROBE_ID is malformed).
#include <cstdlib>

#include "tests/support/requirement_tag.hpp"

TEST(TagProbe, RecordsItsRequirements) { RSMS_VERIFIES("HLR-ACC-001", "LLR-CERT-001"); }

TEST(TagProbe, RecordsAnIdGivenAtRunTime) {
  RSMS_VERIFIES("LLR-CERT-001");
  if (const char* id = std::getenv("RSMS_PROBE_ID")) rsms::test::record_requirements({id});
}

TEST(TagProbe, RecordsInterfaceChecksApart) {
  RSMS_VERIFIES("LLR-CERT-001");
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-CERT-010");
}

TEST(TagProbe, SkipsWhenAsked) {
  RSMS_VERIFIES("LLR-CERT-009");
  if (std::getenv("RSMS_PROBE_SKIP")) GTEST_SKIP() << "asked to skip";
}
