#pragma once
// The DDS options of every rsms process on the bus, in one place: --domain, --partition and --secure DIR
// (with --secure-role), and the participant options they select.
#include <boost/program_options.hpp>

#include <string>

#include "platform/dds/participant.hpp"

namespace rsms::cli {

// Adds --domain N, --partition P, --secure DIR and --secure-role R. `role` is the identity this command takes
// from DIR by default (platform/dds/docs/security.md).
void add_dds_options(boost::program_options::options_description& options, const std::string& role);

// The participant options `vm` selects, named `name`. Throws UsageError for a domain outside 0..232, an unknown
// role, or a security file that is not there (naming it); the files' contents are checked when the participant
// is created (SecurityError, exit 1).
dds::ParticipantOptions dds_participant_options(const boost::program_options::variables_map& vm,
                                                const std::string& name);

// " (secured as ROLE)" or "": for the line a command prints when it starts.
std::string security_note(const dds::ParticipantOptions& options);

}  // namespace rsms::cli
