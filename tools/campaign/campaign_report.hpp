#pragma once
// The fault campaign's report as JSON (the format in tools/docs/campaign.md): the totals (samples, statuses,
// wrong, counters_add_up, ...) and one entry per fault with name, kind, injected, detected, time_to_detect_ms,
// outcome and samples_affected. `injected` is true when every occurrence was, `detected` when the verdict is
// DETECTED; the top says whether the campaign is complete.
#include <string>

#include "tools/campaign/campaign_observer.hpp"

namespace rsms::campaign {

struct RunFacts {
  std::string faults_file;
  double duration_s = 0.0;
  double nominal_rpm = 0.0;
  std::uint64_t corrupted_frames_accepted = 0;  // the acquisition audit's (must be 0)
  std::uint64_t unverifiable_frames = 0;        // the acquisition audit's: accepted, not checkable (must be 0)
  long rss_growth_kb = 0;                       // after the first 10 s
  long rss_peak_kb = 0;
};

std::string to_json(const CampaignReport& report, const RunFacts& facts);

// True when the fault does not fail the run: DETECTED, NOTHING DAMAGED or NOT SCHEDULED, or NOT INJECTED and
// optional in the plan.
bool fault_passed(const FaultResult& fault);

// True when the run passed: nothing wrong, every sample accounted for, every fault passed (fault_passed: every
// fault injected unless optional, every injected one detected unless it damaged nothing), no corrupted frame
// accepted, no accepted frame the audit could not verify, and BladeState flowing again after every kill and partition.
bool passed(const CampaignReport& report, const RunFacts& facts);

}  // namespace rsms::campaign
