#pragma once
// --realtime PRIO for the airborne commands (run, acquisition, estimation, health): every thread of the process
// at SCHED_FIFO priority PRIO (platform/runtime/realtime.hpp), so that the host latency tail does not depend on
// what else the computer runs.
#include <boost/program_options.hpp>

namespace rsms::cli {

void add_realtime_option(boost::program_options::options_description& options);

// Call right after parsing, before the command creates its Fast DDS participant or threads (they inherit the
// policy). Throws UsageError for a priority outside 0..99; std::runtime_error (exit 1) when the system refuses.
void apply_realtime_option(const boost::program_options::variables_map& vm);

}  // namespace rsms::cli
