#pragma once
// Resident memory of this process (VmRSS) and its peak (VmHWM), from /proc/self/status, in kB: the long runs
// (rsms run, rsms acquisition) report them so that a leak shows as growth.
#include <fstream>
#include <string>

namespace rsms::tools {

struct ProcessMemory {
  long rss_kb = -1;  // -1: not readable
  long peak_kb = -1;
};

inline ProcessMemory read_process_memory() {
  ProcessMemory m;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) m.rss_kb = std::stol(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) m.peak_kb = std::stol(line.substr(6));
  }
  return m;
}

}  // namespace rsms::tools
