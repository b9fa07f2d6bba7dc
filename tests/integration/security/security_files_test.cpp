// The checks made on a participant's security files before Fast DDS sees them (platform/dds/security.cpp), on a
// PKI made by make_test_pki.sh: every role's files pass; each kind of bad file is refused with a message that
// names the file and says what is wrong.
#include "platform/dds/security.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/integration/security/test_pki.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::dds::security_files;
using rsms::dds::SecurityError;
using rsms::dds::validate_security_files;
using rsms::test::TestPki;

// The message validate_security_files throws for role `role` in `dir` ("" when it accepts them).
std::string refusal(const std::string& dir, const std::string& role, std::time_t now = std::time(nullptr)) {
  try {
    validate_security_files(security_files(dir, role), now);
  } catch (const SecurityError& e) {
    return e.what();
  }
  return {};
}

// A copy of the PKI named `name` in which `file` is replaced by `source`, and what validating `role` there says.
struct Refused {
  std::string dir;
  std::string why;
  bool says(const std::string& text) const { return why.find(text) != std::string::npos; }
};
Refused refusal_with(const TestPki& pki, const std::string& name, const std::string& file, const std::string& source,
                     const std::string& role) {
  const auto dir = pki.copy(name);
  TestPki::replace(dir, file, source);
  return {dir, refusal(dir, role)};
}

TEST(SecurityFiles, EveryRoleOfTheTestPkiPassesAndFollowsTheNamingConvention) {
  RSMS_VERIFIES("LLR-SEC-001", "LLR-SEC-006");
  const TestPki pki;
  for (const auto role : rsms::dds::kSecurityRoles) {
    EXPECT_EQ(refusal(pki.dir(), std::string(role)), "") << role;
  }
  const auto files = security_files(pki.dir(), "estimation");
  EXPECT_EQ(files.identity_ca, pki.file("identity_ca.cert.pem"));
  EXPECT_EQ(files.certificate, pki.file("estimation.cert.pem"));
  EXPECT_EQ(files.private_key, pki.file("estimation.key.pem"));
  EXPECT_EQ(files.permissions_ca, pki.file("permissions_ca.cert.pem"));
  EXPECT_EQ(files.governance, pki.file("governance.p7s"));
  EXPECT_EQ(files.permissions, pki.file("estimation.permissions.p7s"));
  EXPECT_THROW(security_files(pki.dir(), "../estimation"), SecurityError);
}

TEST(SecurityFiles, TheFastDdsBuiltinPluginsAreSetWithEveryFile) {
  RSMS_VERIFIES("LLR-SEC-001");
  const auto files = security_files("/pki", "pai");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  rsms::dds::add_security_properties(qos, files);
  auto value = [&](const std::string& name) {
    for (const auto& p : qos.properties().properties()) {
      if (p.name() == name) return p.value();
    }
    return std::string("(not set)");
  };
  EXPECT_EQ(value("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_ca"), "file:///pki/identity_ca.cert.pem");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_certificate"), "file:///pki/pai.cert.pem");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.private_key"), "file:///pki/pai.key.pem");
  EXPECT_EQ(value("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions_ca"), "file:///pki/permissions_ca.cert.pem");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.governance"), "file:///pki/governance.p7s");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions"), "file:///pki/pai.permissions.p7s");
  EXPECT_EQ(value("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
}

TEST(SecurityFiles, AMissingFileIsNamed) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto dir = pki.copy("missing");
  std::filesystem::remove(std::filesystem::path(dir) / "estimation.key.pem");
  const auto why = refusal(dir, "estimation");
  EXPECT_NE(why.find("not found"), std::string::npos) << why;
  EXPECT_NE(why.find(dir + "/estimation.key.pem"), std::string::npos) << why;
  const auto no_role = refusal(pki.dir(), "navigator");
  EXPECT_NE(no_role.find(pki.dir() + "/navigator.cert.pem"), std::string::npos) << no_role;
}

TEST(SecurityFiles, AnExpiredOrNotYetValidCertificateIsRefusedWithItsDate) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto r = refusal_with(pki, "expired", "estimation.cert.pem", pki.fixture("expired.cert.pem"), "estimation");
  EXPECT_TRUE(r.says("certificate " + r.dir + "/estimation.cert.pem expired on Jan  2 00:00:00 2020 GMT")) << r.why;
  // A good certificate checked at a time before it was issued (2001).
  const auto early = refusal(pki.dir(), "estimation", 1'000'000'000);
  EXPECT_NE(early.find("is not valid before"), std::string::npos) << early;
}

TEST(SecurityFiles, AGrantOutsideItsValidityIsRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto r = refusal_with(pki, "expired-grant", "estimation.permissions.p7s",
                              pki.fixture("expired_grant.permissions.p7s"), "estimation");
  EXPECT_TRUE(r.says("permissions " + r.dir +
                     "/estimation.permissions.p7s: the grant for "
                     "'CN=rsms-estimation,O=RSMS test PKI,C=DE' is valid from 2019-01-01T00:00:00 to "
                     "2020-01-01T00:00:00 UTC, not now"))
      << r.why;
}

TEST(SecurityFiles, ACertificateFromAnotherCaIsRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto r = refusal_with(pki, "wrong-ca", "estimation.cert.pem", pki.fixture("wrong_ca.cert.pem"), "estimation");
  EXPECT_TRUE(r.says("certificate " + r.dir + "/estimation.cert.pem is not issued by the identity CA " + r.dir +
                     "/identity_ca.cert.pem"))
      << r.why;
}

TEST(SecurityFiles, PermissionsForAnotherSubjectAreRefusedNamingBoth) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto r =
      refusal_with(pki, "mismatch", "estimation.permissions.p7s", pki.file("pai.permissions.p7s"), "estimation");
  EXPECT_TRUE(r.says("permissions " + r.dir + "/estimation.permissions.p7s do not match the certificate " + r.dir +
                     "/estimation.cert.pem"))
      << r.why;
  EXPECT_TRUE(r.says("'CN=rsms-estimation,O=RSMS test PKI,C=DE' has no grant")) << r.why;
  EXPECT_TRUE(r.says("'CN=rsms-pai,O=RSMS test PKI,C=DE'")) << r.why;
}

TEST(SecurityFiles, DocumentsNotSignedByThePermissionsCaAreRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto governance = refusal_with(pki, "forged", "governance.p7s", pki.fixture("forged_governance.p7s"), "pai");
  EXPECT_TRUE(governance.says("governance " + governance.dir + "/governance.p7s is not signed by the permissions CA"))
      << governance.why;
  const auto permissions =
      refusal_with(pki, "forged-permissions", "pai.permissions.p7s", pki.fixture("forged_pai.permissions.p7s"), "pai");
  EXPECT_TRUE(
      permissions.says("permissions " + permissions.dir + "/pai.permissions.p7s is not signed by the permissions CA"))
      << permissions.why;
  const auto unsigned_xml =
      refusal_with(pki, "unsigned", "pai.permissions.p7s", pki.file("pai.permissions.xml"), "pai");
  EXPECT_TRUE(unsigned_xml.says("is not an S/MIME signed document")) << unsigned_xml.why;
}

TEST(SecurityFiles, AKeyOfAnotherIdentityIsRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto r = refusal_with(pki, "other-key", "estimation.key.pem", pki.file("pai.key.pem"), "estimation");
  EXPECT_TRUE(r.says("private key " + r.dir + "/estimation.key.pem does not belong to the certificate")) << r.why;
}

}  // namespace
