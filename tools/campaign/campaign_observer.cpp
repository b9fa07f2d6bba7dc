#include "tools/campaign/campaign_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rsms::campaign {

namespace {

using simulation::FaultKind;
namespace ss = rsms::sample_status;
namespace hs = rsms::health_state;

bool is_camera_fault(FaultKind k) {
  return k == FaultKind::kCameraStall || k == FaultKind::kCameraUnplug || k == FaultKind::kByteCorruption ||
         k == FaultKind::kFrameDrops;
}
bool is_blob_fault(FaultKind k) {
  return k == FaultKind::kSpuriousBlobs || k == FaultKind::kMissingDisk || k == FaultKind::kSun;
}
// The rig's count of what a camera fault changes in its camera's frames; nullopt for kinds without one.
std::optional<std::uint64_t> camera_damage(const simulation::Fault& f, const RigDamage& d) {
  const CameraDamage& c = d[f.camera == 0 ? 0 : 1];
  switch (f.kind) {
    case FaultKind::kCameraStall:
      return c.stalled;
    case FaultKind::kCameraUnplug:
      return c.unplugged;
    case FaultKind::kByteCorruption:
      return c.corrupted;
    case FaultKind::kFrameDrops:
      return c.dropped;
    default:
      return std::nullopt;
  }
}
bool is_speed_fault(FaultKind k) { return k == FaultKind::kRpmStep || k == FaultKind::kRpmRamp; }
bool is_kill(const simulation::Fault& f) { return f.kind == FaultKind::kEstimationKilled; }
bool is_partition(const simulation::Fault& f) { return f.kind == FaultKind::kNetworkPartition; }
// Faults that take the estimation's BladeState writers away from the campaign's bus.
bool cuts_writers(FaultKind k) { return k == FaultKind::kEstimationKilled || k == FaultKind::kNetworkPartition; }

// The same angle again: equal, or both NaN (a MISSING or INVALID record carries NaN angles, and NaN != NaN).
bool same_angle(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void count(StatusCounts& c, ss::SampleStatus s) {
  switch (s) {
    case ss::VALID:
      ++c.valid;
      break;
    case ss::RECOVERED:
      ++c.recovered;
      break;
    case ss::DEGRADED:
      ++c.degraded;
      break;
    case ss::INVALID:
      ++c.invalid;
      break;
    case ss::MISSING:
      ++c.missing;
      break;
  }
}

const char* status_name(ss::SampleStatus s) {
  switch (s) {
    case ss::VALID:
      return "VALID";
    case ss::RECOVERED:
      return "RECOVERED";
    case ss::DEGRADED:
      return "DEGRADED";
    case ss::INVALID:
      return "INVALID";
    case ss::MISSING:
      return "MISSING";
  }
  return "?";
}

const char* state_name(hs::HealthState s) {
  switch (s) {
    case hs::OK:
      return "OK";
    case hs::DEGRADED:
      return "DEGRADED";
    case hs::FAILED:
      return "FAILED";
    case hs::STALE:
      return "STALE";
  }
  return "?";
}

std::string ms_text(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f ms", ms);
  return text;
}

std::string counts_text(const StatusCounts& c) {
  std::string s;
  auto add = [&](const char* name, std::uint64_t n) {
    if (n > 0) s += (s.empty() ? "" : ", ") + std::string(name) + " " + std::to_string(n);
  };
  add("valid", c.valid);
  add("recovered", c.recovered);
  add("degraded", c.degraded);
  add("invalid", c.invalid);
  add("missing", c.missing);
  return s.empty() ? "none" : s;
}

}  // namespace

const char* side_name(int camera) { return camera == 0 ? "left" : "right"; }
const char* camera_unit(int camera) { return camera == 0 ? "camera-L" : "camera-R"; }

CampaignObserver::CampaignObserver(const simulation::FaultPlan& plan, double until_s, double nominal_rpm)
    : plan_(plan),
      nominal_rpm_(nominal_rpm),
      not_injectable_(plan.faults.size()),
      occurrences_(simulation::occurrences_until(plan, until_s)),
      tracks_(occurrences_.size()) {}

void CampaignObserver::not_injectable(std::size_t fault_index, const std::string& reason) {
  not_injectable_.at(fault_index) = reason.empty() ? "this campaign cannot inject it" : reason;
}

void CampaignObserver::injected(std::size_t i, double t_s, const RigDamage& damage) {
  Track& t = tracks_.at(i);
  t.injected = true;
  t.injected_s = t_s;
  t.damaged_before = camera_damage(plan_.faults[occurrences_[i].index], damage).value_or(0);
}

void CampaignObserver::lifted(std::size_t i, double t_s, const RigDamage& damage) {
  Track& t = tracks_.at(i);
  t.lifted = true;
  t.lifted_s = t_s;
  t.damaged_after = camera_damage(plan_.faults[occurrences_[i].index], damage).value_or(0);
}

void CampaignObserver::end_of_run(double t_s, const RigDamage& damage) {
  run_end_s_ = t_s;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].injected && !tracks_[i].lifted) lifted(i, t_s, damage);
}

void CampaignObserver::on_damaged_frame(std::uint64_t seq, int camera, double trigger_s) {
  bool any = false;
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    const auto& o = occurrences_[i];
    // The rig applies a blob-level fault by the plan's time, not by the campaign's switch.
    if (!is_blob_fault(plan_.faults[o.index].kind) || trigger_s < o.start_s || trigger_s >= o.end_s) continue;
    ++tracks_[i].frames_damaged;
    any = true;
  }
  if (any) damaged_[seq] |= 1U << (camera == 0 ? 0 : 1);
}

bool CampaignObserver::open_for_evidence(const Track& t, std::size_t i, double seen_s) const {
  if (!t.injected || t.detected || seen_s < t.injected_s) return false;
  const double end = t.lifted ? t.lifted_s : occurrences_[i].end_s;
  return seen_s <= end + kSettleAfterFaultS;
}

void CampaignObserver::evidence(std::size_t i, double seen_s, const std::string& what) {
  Track& t = tracks_[i];
  t.detected = true;
  t.detect_s = seen_s;
  t.evidence = what;
}

void CampaignObserver::on_trigger(std::uint64_t seq, double trigger_s, bool paired) {
  pending_[seq] = {trigger_s, paired};
  ++totals_.records_seen;
  if (!paired) ++totals_.records_incomplete_seen;
}

void CampaignObserver::on_sample(const rsms::BladeState& s, double trigger_s, double seen_s,
                                 const std::array<double, 3>& error_deg) {
  // Every trigger exactly once; the same answer again (an ownership handover) is not a second sample.
  const std::uint64_t seq = s.seq_no();
  Answer& slot = recent_[seq % recent_.size()];
  if (const auto it = pending_.find(seq); it != pending_.end()) {
    // The record and its answer are counted on two sides of the bus: a status its record cannot give is a
    // sample for another record, or a record counted wrong.
    const bool stereo = s.status() == ss::VALID || s.status() == ss::RECOVERED;
    if (it->second.paired ? s.status() == ss::MISSING : stereo) ++totals_.inconsistent;
    pending_.erase(it);
  } else {
    const bool same = slot.used && slot.seq == seq && slot.status == s.status() && same_angle(slot.lag, s.lag_deg()) &&
                      same_angle(slot.flap, s.flap_deg()) && same_angle(slot.pitch, s.pitch_deg());
    ++(same ? totals_.repeated : totals_.duplicates);
    if (same) return;
    if (totals_.duplicate_examples.size() < 20) {
      char text[256];
      if (slot.used && slot.seq == seq) {
        std::snprintf(text, sizeof text,
                      "seq %llu at %.3f s (trigger %.3f s): first %s %.4f/%.4f/%.4f deg, now %s %.4f/%.4f/%.4f deg: %s",
                      static_cast<unsigned long long>(seq), seen_s, trigger_s, status_name(slot.status), slot.lag,
                      slot.flap, slot.pitch, status_name(s.status()), s.lag_deg(), s.flap_deg(), s.pitch_deg(),
                      s.reason().c_str());
      } else {
        std::snprintf(text, sizeof text,
                      "seq %llu at %.3f s (trigger %.3f s), %s: never triggered, or answered more than %zu samples ago",
                      static_cast<unsigned long long>(seq), seen_s, trigger_s, status_name(s.status()), recent_.size());
      }
      totals_.duplicate_examples.emplace_back(text);
    }
  }
  slot = {seq, s.status(), s.lag_deg(), s.flap_deg(), s.pitch_deg(), true};
  ++totals_.samples;
  count(totals_.statuses, s.status());
  const bool usable = s.status() == ss::VALID || s.status() == ss::RECOVERED || s.status() == ss::DEGRADED;
  if (usable) {
    const double worst = std::max({std::abs(error_deg[0]), std::abs(error_deg[1]), std::abs(error_deg[2])});
    totals_.max_usable_error_deg = std::max(totals_.max_usable_error_deg, worst);
    if (!(worst <= kWrongThresholdDeg)) ++totals_.wrong;  // NaN is wrong too
  }

  const std::string reason = s.reason().to_string();
  // The answer to a frame a blob-level fault damaged (the rig's ground truth): the only evidence of such a fault.
  unsigned damaged_cameras = 0;
  if (const auto d = damaged_.find(seq); d != damaged_.end()) {
    damaged_cameras = d->second;
    damaged_.erase(d);
  }
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    Track& t = tracks_[i];
    if (!t.injected) continue;
    const auto& o = occurrences_[i];
    const double end = t.lifted ? t.lifted_s : o.end_s;
    if (trigger_s >= t.injected_s && trigger_s <= end + kSettleAfterFaultS) count(t.during, s.status());
    if (trigger_s >= end && s.status() == ss::VALID && !t.restored_s) t.restored_s = trigger_s;
    if (trigger_s >= t.injected_s && !t.resumed_trigger_s) t.resumed_trigger_s = trigger_s;
    if (t.lifted && trigger_s >= t.lifted_s && !t.answered_after_lift_s) t.answered_after_lift_s = trigger_s;
    if (t.lifted && seen_s >= t.lifted_s && !t.first_seen_after_lift_s) t.first_seen_after_lift_s = seen_s;
    if (!open_for_evidence(t, i, seen_s)) continue;
    const simulation::Fault& f = plan_.faults[o.index];
    std::string what;
    if (is_camera_fault(f.kind)) {
      const std::string named = std::string(side_name(f.camera)) + ": ";
      if (s.status() != ss::VALID && reason.find(named) != std::string::npos) what = status_name(s.status());
    } else if (is_blob_fault(f.kind)) {
      const bool marked = s.status() == ss::RECOVERED || s.status() == ss::DEGRADED || s.status() == ss::INVALID;
      if (marked && damaged_cameras != 0 && trigger_s >= o.start_s && trigger_s < o.end_s) {
        what = std::string(status_name(s.status())) + " (the " +
               (damaged_cameras == 3   ? "left and right frames"
                : damaged_cameras == 1 ? "left frame"
                                       : "right frame") +
               " damaged by the fault)";
      }
    } else if (f.kind == FaultKind::kLostPulses) {
      if (s.trigger_extrapolated()) what = "trigger_extrapolated";
    }
    if (!what.empty()) evidence(i, seen_s, "sample " + std::to_string(seq) + " " + what + ": " + reason);
  }
}

void CampaignObserver::on_health(const rsms::HealthStatus& h, double seen_s) {
  if (h.state() == hs::OK) return;
  const std::string component = h.component_name().to_string(), unit = h.unit_name().to_string();
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    if (!open_for_evidence(tracks_[i], i, seen_s)) continue;
    const simulation::Fault& f = plan_.faults[occurrences_[i].index];
    // Only a status that names the fault's subject counts: a component's state may still be DEGRADED from
    // an earlier fault, and that is no evidence of this one.
    bool match = false;
    if (is_camera_fault(f.kind)) {
      match = unit == camera_unit(f.camera);
    } else if (f.kind == FaultKind::kLostPulses) {
      match = unit == "trigger";
    } else if (cuts_writers(f.kind)) {
      match = component == "estimation" && h.reason().to_string().find("BladeState writer") != std::string::npos;
    }
    if (match) {
      evidence(i, seen_s,
               "HealthStatus " + component + (unit.empty() ? "" : "/" + unit) + " " + state_name(h.state()) + ": " +
                   h.reason().to_string());
    }
  }
}

void CampaignObserver::on_link(int camera, bool up, const std::string& detail, double seen_s) {
  if (up) return;
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    if (!open_for_evidence(tracks_[i], i, seen_s)) continue;
    const simulation::Fault& f = plan_.faults[occurrences_[i].index];
    if (is_camera_fault(f.kind) && f.camera == camera)
      evidence(i, seen_s, std::string(side_name(camera)) + " camera link down: " + detail);
  }
}

void CampaignObserver::on_harmonics(const rsms::RotorHarmonics& h, double seen_s) {
  if (!(std::abs(h.rpm() - nominal_rpm_) > 0.02 * nominal_rpm_)) return;
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    if (!open_for_evidence(tracks_[i], i, seen_s)) continue;
    const simulation::Fault& f = plan_.faults[occurrences_[i].index];
    if (is_speed_fault(f.kind)) {
      char text[96];
      std::snprintf(text, sizeof text, "RotorHarmonics rpm %.1f (nominal %.1f)", h.rpm(), nominal_rpm_);
      evidence(i, seen_s, text);
    }
  }
}

CampaignReport CampaignObserver::report(std::uint64_t triggers) const {
  return report(ChainCounts{triggers, triggers, totals_.records_incomplete_seen, triggers, 0});
}

CampaignReport CampaignObserver::report(const ChainCounts& chain) const {
  CampaignReport r = totals_;
  r.triggers = chain.triggers;
  r.records = chain.records;
  r.records_incomplete = chain.records_incomplete;
  // A trigger never answered is lost with the process when it came between a kill (less the triggers in flight)
  // and the first trigger answered after it: without a backup until the restarted process answers, with one during the
  // handover (the backup's samples count only once the primary's liveliness is lost). It is lost in the partition
  // when it came between a partition (less the triggers in flight) and the first trigger answered after the link
  // was back (the samples of the partition may still arrive late, retransmitted: those count as answered).
  // Anything else is unaccounted.
  std::vector<Track> tracks = tracks_;
  for (const auto& [seq, pending] : pending_) {
    const double trigger_s = pending.trigger_s;
    std::uint64_t* explained_by = nullptr;
    for (std::size_t i = 0; i < occurrences_.size() && explained_by == nullptr; ++i) {
      Track& t = tracks[i];
      const simulation::Fault& f = plan_.faults[occurrences_[i].index];
      if (!t.injected || trigger_s < t.injected_s - kInFlightAtKillS) continue;
      if (is_kill(f) && (!t.resumed_trigger_s || trigger_s < *t.resumed_trigger_s)) {
        explained_by = &r.lost_with_process;
      } else if (is_partition(f) && (!t.answered_after_lift_s || trigger_s < *t.answered_after_lift_s)) {
        explained_by = &r.lost_in_partition;
      } else {
        continue;
      }
      ++t.lost;
    }
    ++(explained_by != nullptr ? *explained_by : r.unaccounted);
    if (explained_by == nullptr && r.unaccounted_trigger_s.size() < 20) r.unaccounted_trigger_s.push_back(trigger_s);
  }
  // Only counts kept apart: the trigger generator's, the acquisition's, the audit's, the judge's records and the
  // samples from the bus.
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) r.counter_mismatches.push_back(what);
  };
  auto n = [](std::uint64_t v) { return std::to_string(v); };
  check(chain.records == chain.triggers,
        "the acquisition's records " + n(chain.records) + " != the trigger generator's triggers " + n(chain.triggers));
  check(chain.seq_in_order == chain.triggers && chain.seq_duplicates == 0,
        "the audit's seq nos: published in order up to " + n(chain.seq_in_order) + " of " + n(chain.triggers) + ", " +
            n(chain.seq_duplicates) + " twice");
  check(r.records_seen == chain.records,
        "records the judge saw " + n(r.records_seen) + " != the acquisition's records " + n(chain.records));
  check(r.records_incomplete_seen == chain.records_incomplete,
        "incomplete records the judge saw " + n(r.records_incomplete_seen) + " != the acquisition's " +
            n(chain.records_incomplete));
  check(r.samples + r.lost_with_process + r.lost_in_partition == chain.triggers,
        "samples " + n(r.samples) + " + lost with the process " + n(r.lost_with_process) + " + lost in the partition " +
            n(r.lost_in_partition) + " != triggers " + n(chain.triggers));
  check(r.duplicates == 0, n(r.duplicates) + " duplicate samples");
  check(r.unaccounted == 0, n(r.unaccounted) + " triggers unaccounted for");
  check(r.inconsistent == 0, n(r.inconsistent) + " samples whose status contradicts their record");
  r.counters_add_up = r.counter_mismatches.empty();

  // One result per fault of the plan, over its occurrences.
  r.faults.resize(plan_.faults.size());
  for (std::size_t f = 0; f < plan_.faults.size(); ++f) {
    r.faults[f].name = plan_.faults[f].name;
    r.faults[f].kind = std::string(simulation::fault_kind_name(plan_.faults[f].kind));
    r.faults[f].optional = plan_.faults[f].optional;
    r.faults[f].not_injected_reason = not_injectable_[f];
  }
  std::vector<bool> first_seen(plan_.faults.size(), false);
  for (std::size_t i = 0; i < occurrences_.size(); ++i) {
    const Track& t = tracks[i];
    const std::size_t f = occurrences_[i].index;
    FaultResult& res = r.faults[f];
    const simulation::Fault& fault = plan_.faults[f];
    ++res.occurrences;
    if (!t.injected) continue;
    ++res.injected;
    // What the rig says the occurrence changed; faults without such a count (speed, pulses, processes, network)
    // always change something.
    const bool counted = is_blob_fault(fault.kind) || is_camera_fault(fault.kind);
    const std::uint64_t damaged =
        is_blob_fault(fault.kind)
            ? t.frames_damaged
            : (t.lifted && t.damaged_after >= t.damaged_before ? t.damaged_after - t.damaged_before : 0);
    if (counted) res.frames_damaged += damaged;
    res.during.valid += t.during.valid;
    res.during.recovered += t.during.recovered;
    res.during.degraded += t.during.degraded;
    res.during.invalid += t.during.invalid;
    res.during.missing += t.during.missing;
    res.samples_affected += t.during.total() - t.during.valid + t.lost;
    (is_partition(fault) ? res.lost_in_partition : res.lost_with_process) += t.lost;
    // Nothing damaged: nothing to detect, and whatever was reported meanwhile was not this fault's doing.
    const bool nothing_damaged = counted && t.lifted && damaged == 0;
    if (nothing_damaged) {
      ++res.nothing_damaged;
    } else if (t.detected) {
      ++res.detected;
    }
    if (t.detected && !nothing_damaged) {
      const double ms = (*t.detect_s - t.injected_s) * 1000.0;
      res.time_to_detect_ms = std::max(res.time_to_detect_ms.value_or(0.0), ms);
      if (!first_seen[f]) res.detected_by = t.evidence;
      first_seen[f] = true;
    }
    const double end = t.lifted ? t.lifted_s : occurrences_[i].end_s;
    if (t.restored_s)
      res.restored_after_ms = std::max(res.restored_after_ms.value_or(0.0), (*t.restored_s - end) * 1000.0);
    if (cuts_writers(fault.kind) && t.first_seen_after_lift_s)
      res.resumed_after_ms = std::max(res.resumed_after_ms.value_or(0.0), (*t.first_seen_after_lift_s - end) * 1000.0);
    const bool resumed_in_time = t.first_seen_after_lift_s && *t.first_seen_after_lift_s - end <= kResumeWithinS;
    if (cuts_writers(fault.kind) && t.lifted && run_end_s_ - end > kResumeWithinS && !resumed_in_time) {
      ++r.not_resumed;
      ++res.not_resumed;
    }
  }
  r.complete = true;
  for (auto& res : r.faults) {
    if (res.occurrences == 0) {
      res.verdict = kNotScheduled;
      r.not_scheduled.push_back(res.name);
    } else if (res.injected < res.occurrences) {
      res.verdict = kNotInjected;
      r.not_injected.push_back(res.name);
      if (res.not_injected_reason.empty()) res.not_injected_reason = "not switched on by the campaign";
    } else {
      res.verdict = res.detected + res.nothing_damaged < res.injected ? kNotDetected
                    : res.detected > 0                                ? kDetected
                                                                      : kNothingDamaged;
    }
    r.complete = r.complete && res.verdict != kNotScheduled && res.verdict != kNotInjected;
    std::string o;
    if (res.injected == 0) {
      o = res.occurrences == 0 ? "not scheduled within the run's duration"
                               : "not injected: " + res.not_injected_reason + (res.optional ? " (optional)" : "");
    } else {
      o = std::to_string(res.detected) + " of " + std::to_string(res.injected) + " occurrences detected";
      if (res.nothing_damaged > 0)
        o += " (" + std::to_string(res.nothing_damaged) + " damaged nothing: nothing to detect)";
      if (res.time_to_detect_ms) o += " (worst " + ms_text(*res.time_to_detect_ms) + ")";
      o += "; samples " + counts_text(res.during);
      if (res.frames_damaged > 0) o += "; frames damaged " + std::to_string(res.frames_damaged);
      if (res.lost_with_process > 0)
        o += "; " + std::to_string(res.lost_with_process) +
             " triggers without a BladeState (in the killed process, or while no estimation was alive)";
      if (res.lost_in_partition > 0)
        o += "; " + std::to_string(res.lost_in_partition) +
             " triggers without a BladeState (in flight or sent while the network was partitioned)";
      if (res.resumed_after_ms) o += "; BladeState flowing again " + ms_text(*res.resumed_after_ms) + " after the end";
      if (res.not_resumed > 0)
        o += "; " + std::to_string(res.not_resumed) + " occurrences after which BladeState did not flow again";
      o += res.restored_after_ms ? "; VALID again " + ms_text(*res.restored_after_ms) + " after the end"
                                 : "; no VALID sample after the end";
    }
    res.outcome = o;
  }
  return r;
}

}  // namespace rsms::campaign
