#pragma once
// Real-time scheduling for the airborne processes. On a shared or loaded computer the host latency tail is
// scheduling, not work: the median frame-bytes-to-subscriber path is about 0.1 ms, but each hand-over between
// threads (link reader, strands, Fast DDS's send and receive threads) can wait milliseconds behind ordinary
// processes. SCHED_FIFO threads run before every SCHED_OTHER thread, and they block on I/O, so they cannot
// starve the machine.
namespace rsms::platform {

// Puts the calling thread in SCHED_FIFO at `priority` (1..99). Threads and processes it creates afterwards
// inherit the policy, so call it first, before the Fast DDS participant and the runtime's threads exist.
// Throws std::runtime_error naming the priority and the reason (EPERM: root or CAP_SYS_NICE is needed).
void run_realtime(int priority);

}  // namespace rsms::platform
