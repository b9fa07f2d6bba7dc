#include "components/acquisition/reported_trigger.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace rsms::acquisition {

using std::chrono::nanoseconds;

std::string validate(const ReportedTriggerConfig& c) {
  std::ostringstream why;
  if (c.triggers_per_rev < 1 || c.triggers_per_rev > 255) {
    why << "triggers_per_rev = " << c.triggers_per_rev << " is outside 1..255";
  } else if (!(c.psi0_deg >= 0.0 && c.psi0_deg < 360.0 / c.triggers_per_rev)) {
    why << "psi0_deg = " << c.psi0_deg << " is outside [0, " << 360.0 / c.triggers_per_rev << ")";
  } else if (c.link_latency < nanoseconds::zero() || c.link_latency >= std::chrono::seconds(1)) {
    why << "link_latency = " << c.link_latency.count() << " ns is outside [0, 1e9) ns";
  } else if (c.max_filled_gap < 1 || c.max_filled_gap > (1U << 20)) {
    why << "max_filled_gap = " << c.max_filled_gap << " is outside 1..1048576";
  }
  return why.str();
}

nanoseconds serial_frame_time(std::uint32_t bytes, unsigned baud) {
  if (baud == 0) return nanoseconds::zero();
  return nanoseconds(static_cast<std::int64_t>(bytes) * 10 * 1'000'000'000 / baud);
}

ReportedTriggerConverter::ReportedTriggerConverter(ReportedTriggerConfig config) : config_(config) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("ReportedTriggerConfig: " + why);
  }
}

Trigger ReportedTriggerConverter::make(std::uint64_t seq, std::uint32_t revolution, std::uint16_t k, nanoseconds t,
                                       bool extrapolated) const {
  Trigger out;
  out.seq_no = seq;
  out.revolution = revolution;
  out.k = k;
  out.time = t;
  out.azimuth_deg = config_.psi0_deg + 360.0 * k / config_.triggers_per_rev;
  out.extrapolated = extrapolated;
  return out;
}

void ReportedTriggerConverter::on_report(const TriggerReport& r, nanoseconds arrival, const Sink& out) {
  ++counters_.reports;
  if (r.triggers_per_rev != config_.triggers_per_rev) {
    // The TG and the host disagree on N: azimuths and pairing would be wrong for every trigger.
    ++counters_.refused_n;
    return;
  }
  const bool extrapolated = (r.flags & kTriggerFlagExtrapolated) != 0;
  const bool pulse_lost = (r.flags & kTriggerFlagPulseLost) != 0;
  // Reports arrive in firing order, but the host's scheduling can stamp a later one earlier: keep time monotonic.
  nanoseconds t = arrival - config_.link_latency;
  if (last_) t = std::max(t, last_->time);

  std::uint64_t seq = r.counter;  // the first epoch keeps the counter itself: the cameras' frame counters pair
  if (last_) {
    const std::uint32_t delta = r.counter - last_counter_;
    const bool restart = (r.flags & kTriggerFlagRestart) != 0;
    if (!restart && (delta == 0 || delta >= 0x8000'0000U)) {
      ++counters_.refused_stale;
      return;
    }
    if (restart || delta > config_.max_filled_gap + 1U) {
      ++counters_.epochs;
      seq = last_->seq_no + 1;
    } else {
      // Triggers fired whose reports were lost: stepped on in (revolution, k), time between the neighbours.
      const Trigger prev = *last_;
      std::uint32_t rev = prev.revolution;
      std::uint16_t k = prev.k;
      for (std::uint32_t i = 1; i < delta; ++i) {
        if (++k == config_.triggers_per_rev) {
          k = 0;
          ++rev;
        }
        const nanoseconds ti = prev.time + (t - prev.time) * i / delta;
        ReportedTrigger filled{make(prev.seq_no + i, rev, k, ti, true), false, true};
        ++counters_.filled;
        ++counters_.triggers;
        out(filled);
      }
      seq = prev.seq_no + delta;
    }
  }
  ReportedTrigger own{make(seq, r.revolution, r.k, t, extrapolated), pulse_lost, false};
  last_ = own.trigger;
  last_counter_ = r.counter;
  ++counters_.triggers;
  if (extrapolated) ++counters_.extrapolated;
  if (pulse_lost) ++counters_.pulse_lost;
  out(own);
}

}  // namespace rsms::acquisition
