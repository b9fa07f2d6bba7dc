#include "tools/campaign/campaign_report.hpp"

#include <sstream>

#include "tools/rsms/json_writer.hpp"

namespace rsms::campaign {

namespace {

namespace json = cli::json;

std::string optional_number(const std::optional<double>& v) { return v ? json::number(*v) : "null"; }

std::string counts(const StatusCounts& c) {
  std::ostringstream s;
  s << "{\"valid\": " << c.valid << ", \"recovered\": " << c.recovered << ", \"degraded\": " << c.degraded
    << ", \"invalid\": " << c.invalid << ", \"missing\": " << c.missing << "}";
  return s.str();
}

bool all_injected(const FaultResult& f) { return f.occurrences > 0 && f.injected == f.occurrences; }
bool all_detected(const FaultResult& f) { return f.verdict == kDetected; }

std::string names(const std::vector<std::string>& list) {
  std::string s = "[";
  for (std::size_t i = 0; i < list.size(); ++i) s += (i ? ", " : "") + json::string(list[i]);
  return s + "]";
}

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
  std::ostringstream s;
  s << "{\n  \"faults_file\": " << json::string(facts.faults_file)
    << ",\n  \"duration_s\": " << json::number(facts.duration_s)
    << ",\n  \"nominal_rpm\": " << json::number(facts.nominal_rpm)
    << ",\n  \"complete\": " << (r.complete ? "true" : "false") << ",\n  \"not_injected\": " << names(r.not_injected)
    << ",\n  \"not_scheduled\": " << names(r.not_scheduled) << ",\n  \"triggers\": " << r.triggers
    << ",\n  \"records\": " << r.records << ",\n  \"records_seen\": " << r.records_seen
    << ",\n  \"records_incomplete\": " << r.records_incomplete
    << ",\n  \"records_incomplete_seen\": " << r.records_incomplete_seen << ",\n  \"samples\": " << r.samples
    << ",\n  \"statuses\": " << counts(r.statuses) << ",\n  \"wrong\": " << r.wrong
    << ",\n  \"wrong_threshold_deg\": " << json::number(kWrongThresholdDeg)
    << ",\n  \"max_usable_error_deg\": " << json::number(r.max_usable_error_deg)
    << ",\n  \"duplicates\": " << r.duplicates << ",\n  \"duplicate_examples\": [";
  for (std::size_t i = 0; i < r.duplicate_examples.size(); ++i)
    s << (i ? ", " : "") << json::string(r.duplicate_examples[i]);
  s << "],\n  \"repeated_at_handover\": " << r.repeated << ",\n  \"lost_with_process\": " << r.lost_with_process
    << ",\n  \"lost_in_partition\": " << r.lost_in_partition << ",\n  \"not_resumed\": " << r.not_resumed
    << ",\n  \"unaccounted\": " << r.unaccounted << ",\n  \"unaccounted_trigger_s\": [";
  for (std::size_t i = 0; i < r.unaccounted_trigger_s.size(); ++i)
    s << (i ? ", " : "") << json::number(r.unaccounted_trigger_s[i]);
  s << "]"
    << ",\n  \"inconsistent\": " << r.inconsistent
    << ",\n  \"corrupted_frames_accepted\": " << facts.corrupted_frames_accepted
    << ",\n  \"unverifiable_frames\": " << facts.unverifiable_frames
    << ",\n  \"counters_add_up\": " << (r.counters_add_up ? "true" : "false")
    << ",\n  \"counter_mismatches\": " << names(r.counter_mismatches)
    << ",\n  \"memory_kb\": {\"rss_growth_after_10s\": " << facts.rss_growth_kb << ", \"peak\": " << facts.rss_peak_kb
    << "},\n  \"passed\": " << (passed(r, facts) ? "true" : "false") << ",\n  \"faults\": [";
  for (std::size_t i = 0; i < r.faults.size(); ++i) {
    const FaultResult& f = r.faults[i];
    s << (i == 0 ? "\n" : ",\n") << "    {\"name\": " << json::string(f.name) << ", \"kind\": " << json::string(f.kind)
      << ", \"optional\": " << (f.optional ? "true" : "false") << ", \"verdict\": " << json::string(f.verdict)
      << ", \"not_injected_reason\": " << json::string(f.not_injected_reason) << ", \"occurrences\": " << f.occurrences
      << ", \"injected\": " << (all_injected(f) ? "true" : "false") << ", \"occurrences_injected\": " << f.injected
      << ", \"detected\": " << (all_detected(f) ? "true" : "false") << ", \"occurrences_detected\": " << f.detected
      << ", \"occurrences_nothing_damaged\": " << f.nothing_damaged
      << ", \"time_to_detect_ms\": " << optional_number(f.time_to_detect_ms)
      << ", \"detected_by\": " << json::string(f.detected_by) << ", \"outcome\": " << json::string(f.outcome)
      << ", \"samples_affected\": " << f.samples_affected << ", \"samples_during\": " << counts(f.during)
      << ", \"frames_damaged\": " << f.frames_damaged << ", \"lost_with_process\": " << f.lost_with_process
      << ", \"lost_in_partition\": " << f.lost_in_partition
      << ", \"resumed_after_ms\": " << optional_number(f.resumed_after_ms) << ", \"not_resumed\": " << f.not_resumed
      << ", \"restored_after_ms\": " << optional_number(f.restored_after_ms) << "}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

}  // namespace rsms::campaign
