#pragma once
// From the trigger unit's reports to the acquisition's triggers (issue 17 item 2; docs/trigger-link-icd.md). The TG
// fires the cameras itself and reports each trigger it fired on the trigger link; the host opens one sample per
// reported trigger (AcquisitionComponent::on_external_trigger) and pairs the camera frames with it. Pure logic:
// the arrival time is given, nothing reads a clock; state is the last trigger issued.
//
//  - seq_no is the TG's counter unwrapped to 64 bits (modular difference from the previous report), so that its
//    low 32 bits are the cameras' frame counter (they count the same trigger pulses, ICD §2): the assembler pairs
//    with counter_offset 0.
//  - time is the host steady clock at the report's arrival less the link's known latency (the report's own
//    transmission time and the TG's reporting delay): the host's estimate of when the images were taken.
//  - A report lost on the link (a corrupted frame: the counter jumps by more than one) still stands for triggers the
//    TG fired and the cameras took: each one missed is issued before the report that follows it, (revolution, k)
//    stepped on from the previous trigger, its time interpolated between its neighbours, flagged extrapolated (no
//    report timed it). By the time it is issued its frames have come and gone (counted as frames of no trigger), so
//    it ends as a MISSING record: every trigger the TG fired ends as one record, none is estimated without its
//    report.
//  - A report whose counter does not advance (a repeat, or an older one) is refused and counted: triggers go
//    forward only.
//  - The RESTART flag, or a jump beyond max_filled_gap, starts a new epoch: seq_no continues from the last one
//    (records stay contiguous) and the unwrap restarts from the new counter. Known limit: after a TG restart the
//    cameras' counters no longer equal seq_no's low bits, so their frames are not paired until the acquisition is
//    restarted with the cameras (the assembler's counter offset is fixed at start).
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "components/acquisition/trigger_generator.hpp"
#include "components/acquisition/trigger_input.hpp"

namespace rsms::acquisition {

struct ReportedTriggerConfig {
  int triggers_per_rev = 7;  // N the host is configured for; a report with another N is refused
  double psi0_deg = 0.0;     // azimuth of k = 0: psi_k = psi0 + 360 k / N, deg, [0, 360/N)
  // Trigger to report arrival on the link, subtracted from the arrival time: at least the frame's transmission
  // (25 bytes x 10 bits / baud: 2.17 ms at 115200 baud) plus the TG's reporting delay. >= 0, < 1 s.
  std::chrono::nanoseconds link_latency{0};
  // The longest run of lost reports filled in; a longer jump starts a new epoch. 1..2^20.
  std::uint32_t max_filled_gap = 4096;
};

// "" if usable, else the key, its value and its bound.
std::string validate(const ReportedTriggerConfig& config);

// The frame time of a report that takes `bytes` bytes at `baud` bits per second on an 8N1 line (10 bits a byte).
std::chrono::nanoseconds serial_frame_time(std::uint32_t bytes, unsigned baud);

// One trigger for the acquisition, with what the report said beyond the Trigger.
struct ReportedTrigger {
  Trigger trigger;
  bool pulse_lost = false;  // the TG had no 1/rev pulse for this revolution (ICD §4 bit 1)
  bool filled = false;      // its report was lost on the link: issued from its neighbours
};

struct ReportedTriggerCounters {
  std::uint64_t reports = 0;        // reports given to on_report()
  std::uint64_t triggers = 0;       // triggers handed out (reported + filled)
  std::uint64_t filled = 0;         // triggers whose report was lost on the link
  std::uint64_t refused_stale = 0;  // reports whose counter did not advance
  std::uint64_t refused_n = 0;      // reports with another N than configured
  std::uint64_t epochs = 0;         // new epochs after the first: RESTART flag or a jump beyond max_filled_gap
  std::uint64_t extrapolated = 0;   // reported triggers flagged extrapolated by the TG
  std::uint64_t pulse_lost = 0;     // reported triggers flagged pulse lost
};

class ReportedTriggerConverter {
 public:
  using Sink = std::function<void(const ReportedTrigger&)>;
  explicit ReportedTriggerConverter(ReportedTriggerConfig config);  // throws std::invalid_argument if invalid

  // One report as it arrived (host steady clock). Calls `out` for every trigger it stands for, in firing order:
  // the filled triggers of lost reports first, then its own; not at all for a refused report. Times handed out
  // never decrease.
  void on_report(const TriggerReport& report, std::chrono::nanoseconds arrival, const Sink& out);

  const ReportedTriggerCounters& counters() const { return counters_; }
  const ReportedTriggerConfig& config() const { return config_; }

 private:
  Trigger make(std::uint64_t seq, std::uint32_t revolution, std::uint16_t k, std::chrono::nanoseconds t,
               bool extrapolated) const;

  ReportedTriggerConfig config_;
  ReportedTriggerCounters counters_{};
  std::optional<Trigger> last_;     // the last trigger handed out
  std::uint32_t last_counter_ = 0;  // its TG counter
};

}  // namespace rsms::acquisition
