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
  const auto dir = pki.copy("expired");
  TestPki::replace(dir, "estimation.cert.pem", pki.fixture("expired.cert.pem"));
  const auto why = refusal(dir, "estimation");
  EXPECT_NE(why.find("certificate " + dir + "/estimation.cert.pem expired on Jan  2 00:00:00 2020 GMT"),
            std::string::npos)
      << why;
  // A good certificate checked at a time before it was issued (2001).
  const auto early = refusal(pki.dir(), "estimation", 1'000'000'000);
  EXPECT_NE(early.find("is not valid before"), std::string::npos) << early;
}

TEST(SecurityFiles, ACertificateFromAnotherCaIsRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto dir = pki.copy("wrong-ca");
  TestPki::replace(dir, "estimation.cert.pem", pki.fixture("wrong_ca.cert.pem"));
  const auto why = refusal(dir, "estimation");
  EXPECT_NE(why.find("certificate " + dir + "/estimation.cert.pem is not issued by the identity CA " + dir +
                     "/identity_ca.cert.pem"),
            std::string::npos)
      << why;
}

TEST(SecurityFiles, PermissionsForAnotherSubjectAreRefusedNamingBoth) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto dir = pki.copy("mismatch");
  TestPki::replace(dir, "estimation.permissions.p7s", pki.file("pai.permissions.p7s"));
  const auto why = refusal(dir, "estimation");
  EXPECT_NE(why.find("permissions " + dir + "/estimation.permissions.p7s do not match the certificate " + dir +
                     "/estimation.cert.pem"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("'CN=rsms-estimation,O=RSMS test PKI,C=DE' has no grant"), std::string::npos) << why;
  EXPECT_NE(why.find("'CN=rsms-pai,O=RSMS test PKI,C=DE'"), std::string::npos) << why;
}

TEST(SecurityFiles, DocumentsNotSignedByThePermissionsCaAreRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto dir = pki.copy("forged");
  TestPki::replace(dir, "governance.p7s", pki.fixture("forged_governance.p7s"));
  const auto why = refusal(dir, "pai");
  EXPECT_NE(why.find("governance " + dir + "/governance.p7s is not signed by the permissions CA"), std::string::npos)
      << why;
  const auto dir2 = pki.copy("forged-permissions");
  TestPki::replace(dir2, "pai.permissions.p7s", pki.fixture("forged_pai.permissions.p7s"));
  const auto why2 = refusal(dir2, "pai");
  EXPECT_NE(why2.find("permissions " + dir2 + "/pai.permissions.p7s is not signed by the permissions CA"),
            std::string::npos)
      << why2;
  // Not a signed document at all.
  TestPki::replace(dir2, "pai.permissions.p7s", pki.file("pai.permissions.xml"));
  const auto why3 = refusal(dir2, "pai");
  EXPECT_NE(why3.find("is not an S/MIME signed document"), std::string::npos) << why3;
}

TEST(SecurityFiles, AKeyOfAnotherIdentityIsRefused) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  const auto dir = pki.copy("other-key");
  TestPki::replace(dir, "estimation.key.pem", pki.file("pai.key.pem"));
  const auto why = refusal(dir, "estimation");
  EXPECT_NE(why.find("private key " + dir + "/estimation.key.pem does not belong to the certificate"),
            std::string::npos)
      << why;
}

}  // namespace
