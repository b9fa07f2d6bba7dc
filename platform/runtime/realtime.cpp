#include "platform/runtime/realtime.hpp"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rsms::platform {

void run_realtime(int priority) {
  const int low = sched_get_priority_min(SCHED_FIFO);
  const int high = sched_get_priority_max(SCHED_FIFO);
  if (priority < low || priority > high) {
    throw std::runtime_error("real-time priority " + std::to_string(priority) + " is outside " + std::to_string(low) +
                             ".." + std::to_string(high));
  }
  sched_param param{};
  param.sched_priority = priority;
  // pid 0: the calling thread (Linux applies sched_setscheduler per thread).
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    const int error = errno;
    throw std::runtime_error("cannot run at real-time priority " + std::to_string(priority) + " (SCHED_FIFO): " +
                             std::strerror(error) + (error == EPERM ? " (needs root or CAP_SYS_NICE)" : ""));
  }
}

}  // namespace rsms::platform
