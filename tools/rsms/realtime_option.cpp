#include "tools/rsms/realtime_option.hpp"

#include <cstdio>
#include <string>

#include "platform/runtime/realtime.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

void add_realtime_option(po::options_description& options) {
  options.add_options()("realtime", po::value<int>()->default_value(0)->value_name("PRIO"),
                        "run every thread at SCHED_FIFO priority 1..99 (needs root or CAP_SYS_NICE; 0: the normal "
                        "scheduler): on a loaded computer the latency tail is scheduling");
}

void apply_realtime_option(const po::variables_map& vm) {
  const int priority = vm["realtime"].as<int>();
  if (priority < 0 || priority > 99) {
    throw UsageError{"--realtime must be 0..99 (got " + std::to_string(priority) + ")"};
  }
  if (priority > 0) platform::run_realtime(priority);
}

}  // namespace rsms::cli
