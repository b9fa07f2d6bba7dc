#include "tools/campaign/campaign_report.hpp"

#include "tools/json/json.hpp"

namespace rsms::campaign {

namespace {

using json::Json;

Json counts(const StatusCounts& c) {
  return Json{{"valid", c.valid},
              {"recovered", c.recovered},
              {"degraded", c.degraded},
              {"invalid", c.invalid},
              {"missing", c.missing}};
}

bool all_injected(const FaultResult& f) { return f.occurrences > 0 && f.injected == f.occurrences; }
bool all_detected(const FaultResult& f) { return f.verdict == kDetected; }

}  // namespace

bool fault_passed(const FaultResult& f) {
  if (f.verdict == kNotInjected) return f.optional;
  return f.verdict != kNotDetected;
}

bool passed(const CampaignReport& r, const RunFacts& facts) {
  bool ok = r.wrong == 0 && r.counters_add_up && facts.corrupted_frames_accepted == 0 &&
            facts.unverifiable_frames == 0 && r.samples > 0 && r.not_resumed == 0;
  for (const auto& f : r.faults) ok = ok && fault_passed(f);
  return ok;
}

std::string to_json(const CampaignReport& r, const RunFacts& facts) {
  Json faults = Json::array();
  for (const FaultResult& f : r.faults) {
    faults.push_back(Json{{"name", f.name},
                          {"kind", f.kind},
                          {"optional", f.optional},
                          {"verdict", f.verdict},
                          {"not_injected_reason", f.not_injected_reason},
                          {"occurrences", f.occurrences},
                          {"injected", all_injected(f)},
                          {"occurrences_injected", f.injected},
                          {"detected", all_detected(f)},
                          {"occurrences_detected", f.detected},
                          {"occurrences_nothing_damaged", f.nothing_damaged},
                          {"time_to_detect_ms", json::number_or_null(f.time_to_detect_ms)},
                          {"detected_by", f.detected_by},
                          {"outcome", f.outcome},
                          {"samples_affected", f.samples_affected},
                          {"samples_during", counts(f.during)},
                          {"frames_damaged", f.frames_damaged},
                          {"lost_with_process", f.lost_with_process},
                          {"lost_in_partition", f.lost_in_partition},
                          {"resumed_after_ms", json::number_or_null(f.resumed_after_ms)},
                          {"not_resumed", f.not_resumed},
                          {"restored_after_ms", json::number_or_null(f.restored_after_ms)}});
  }
  const Json report{{"faults_file", facts.faults_file},
                    {"duration_s", facts.duration_s},
                    {"nominal_rpm", facts.nominal_rpm},
                    {"complete", r.complete},
                    {"not_injected", r.not_injected},
                    {"not_scheduled", r.not_scheduled},
                    {"triggers", r.triggers},
                    {"records", r.records},
                    {"records_seen", r.records_seen},
                    {"records_incomplete", r.records_incomplete},
                    {"records_incomplete_seen", r.records_incomplete_seen},
                    {"samples", r.samples},
                    {"statuses", counts(r.statuses)},
                    {"wrong", r.wrong},
                    {"wrong_threshold_deg", kWrongThresholdDeg},
                    {"max_usable_error_deg", r.max_usable_error_deg},
                    {"duplicates", r.duplicates},
                    {"duplicate_examples", r.duplicate_examples},
                    {"repeated_at_handover", r.repeated},
                    {"lost_with_process", r.lost_with_process},
                    {"lost_in_partition", r.lost_in_partition},
                    {"not_resumed", r.not_resumed},
                    {"unaccounted", r.unaccounted},
                    {"unaccounted_trigger_s", r.unaccounted_trigger_s},
                    {"inconsistent", r.inconsistent},
                    {"corrupted_frames_accepted", facts.corrupted_frames_accepted},
                    {"unverifiable_frames", facts.unverifiable_frames},
                    {"counters_add_up", r.counters_add_up},
                    {"counter_mismatches", r.counter_mismatches},
                    {"memory_kb", Json{{"rss_growth_after_10s", facts.rss_growth_kb}, {"peak", facts.rss_peak_kb}}},
                    {"passed", passed(r, facts)},
                    {"faults", faults}};
  return json::to_text(report, 2) + "\n";
}

}  // namespace rsms::campaign
