#include "tools/rsms/dds_options.hpp"

#include <algorithm>

#include "platform/dds/security.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

void add_dds_options(po::options_description& options, const std::string& role) {
  options.add_options()("domain", po::value<int>()->default_value(0)->value_name("N"), "DDS domain id (0..232)")(
      "partition", po::value<std::string>()->default_value("")->value_name("P"),
      "DDS partition (empty: the default partition)")(
      "secure", po::value<std::string>()->value_name("DIR"),
      "DDS Security: authenticate, encrypt and obey the permissions with the files in DIR "
      "(platform/dds/security/make_test_pki.sh makes a test set)")(
      "secure-role", po::value<std::string>()->default_value(role)->value_name("ROLE"),
      "the identity in DIR to use (with --secure)");
}

dds::ParticipantOptions dds_participant_options(const po::variables_map& vm, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = vm["domain"].as<int>();
  if (o.domain_id < 0 || o.domain_id > 232) {
    throw UsageError{"--domain must be 0..232 (got " + std::to_string(o.domain_id) + ")"};
  }
  o.partition = vm["partition"].as<std::string>();
  o.name = name;
  const std::string role = vm["secure-role"].as<std::string>();
  if (vm.count("secure") == 0) {
    if (!vm["secure-role"].defaulted()) throw UsageError{"--secure-role goes with --secure"};
    return o;
  }
  if (std::find(dds::kSecurityRoles.begin(), dds::kSecurityRoles.end(), role) == dds::kSecurityRoles.end()) {
    std::string roles;
    for (const auto r : dds::kSecurityRoles) roles += (roles.empty() ? "" : ", ") + std::string(r);
    throw UsageError{"--secure-role '" + role + "' is not a role (" + roles + ")"};
  }
  o.security_dir = vm["secure"].as<std::string>();
  o.security_role = role;
  const auto files = dds::security_files(o.security_dir, role);
  for (const auto* path : {&files.identity_ca, &files.certificate, &files.private_key, &files.permissions_ca,
                           &files.governance, &files.permissions}) {
    require_readable_file("--secure", *path);
  }
  return o;
}

std::string security_note(const dds::ParticipantOptions& options) {
  return options.security_dir.empty() ? std::string() : " (secured as " + options.security_role + ")";
}

}  // namespace rsms::cli
