#pragma once
// DDS Security for RSMS participants (platform/dds/docs/security.md): where a role's identity, permissions and
// the shared governance are found in a security directory, the checks we make before Fast DDS sees them, and
// the Fast DDS 2.9 builtin-plugin properties (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC).
// Why check ourselves: given a bad file, Fast DDS only returns a null participant and logs noise; a process
// must refuse to start saying which file is wrong and why.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <array>
#include <ctime>
#include <string>
#include <string_view>

#include "platform/dds/participant.hpp"

namespace rsms::dds {

// A security file is missing, unreadable, malformed, expired, from the wrong CA or does not match; the message
// names the file and what is wrong.
struct SecurityError : DdsError {
  using DdsError::DdsError;
};

// The roles make_test_pki.sh gives an identity (what each may publish and subscribe: docs/security.md).
inline constexpr std::array<std::string_view, 7> kSecurityRoles{"acquisition", "estimation", "health", "pai",
                                                                "recorder",    "run",        "replay"};

// The files of one participant. Naming convention in a security directory DIR, for role R:
//   DIR/identity_ca.cert.pem  DIR/permissions_ca.cert.pem  DIR/governance.p7s       (shared)
//   DIR/R.cert.pem  DIR/R.key.pem  DIR/R.permissions.p7s                            (the role's own)
struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// The files of `role` in `dir` (absolute paths). Throws SecurityError for a role name that is not [a-z_]+.
SecurityFiles security_files(const std::string& dir, const std::string& role);

// Every file readable and well formed; the certificate within its validity at `now`, issued by the identity CA
// and matching the private key; governance and permissions signed by the permissions CA; a permissions grant
// whose subject is the certificate's subject and whose validity contains `now`. Throws SecurityError.
void validate_security_files(const SecurityFiles& files, std::time_t now = std::time(nullptr));

// Sets the Fast DDS builtin security plugins and their files on `qos`.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace rsms::dds
