#include "simulation/fault_plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>

#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"
#include "platform/runtime/data_paths.hpp"

namespace rsms::simulation {

namespace {

using config::ConfigError;
using config::format_number;

struct KindName {
  FaultKind kind;
  std::string_view name;
};
constexpr std::array<KindName, 12> kKinds{{
    {FaultKind::kCameraStall, "camera_stall"},
    {FaultKind::kCameraUnplug, "camera_unplug"},
    {FaultKind::kByteCorruption, "byte_corruption"},
    {FaultKind::kFrameDrops, "frame_drops"},
    {FaultKind::kSun, "sun"},
    {FaultKind::kSpuriousBlobs, "spurious_blobs"},
    {FaultKind::kMissingDisk, "missing_disk"},
    {FaultKind::kRpmStep, "rpm_step"},
    {FaultKind::kRpmRamp, "rpm_ramp"},
    {FaultKind::kLostPulses, "lost_pulses"},
    {FaultKind::kEstimationKilled, "estimation_killed"},
    {FaultKind::kNetworkPartition, "network_partition"},
}};

std::string kind_list() {
  std::string s;
  for (const auto& k : kKinds) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

bool is_camera_fault(FaultKind k) {
  return k == FaultKind::kCameraStall || k == FaultKind::kCameraUnplug || k == FaultKind::kByteCorruption ||
         k == FaultKind::kFrameDrops;
}
bool has_rate(FaultKind k) {
  return k == FaultKind::kByteCorruption || k == FaultKind::kFrameDrops || k == FaultKind::kSpuriousBlobs ||
         k == FaultKind::kMissingDisk;
}
bool changes_speed(FaultKind k) { return k == FaultKind::kRpmStep || k == FaultKind::kRpmRamp; }

// The keys a fault of `kind` may have, beyond name, kind, start_s, duration_s and optional.
std::set<std::string> keys_of(FaultKind k) {
  std::set<std::string> keys{"name", "kind", "start_s", "duration_s", "optional"};
  if (is_camera_fault(k)) keys.insert("camera");
  if (has_rate(k)) keys.insert("rate");
  if (k == FaultKind::kSun) keys.insert("position");
  if (changes_speed(k)) keys.insert("rpm_percent");
  if (k == FaultKind::kEstimationKilled) keys.insert("backup");
  return keys;
}

// Reads fault i of the file; every error names faults[i].key.
class FaultReader {
 public:
  FaultReader(const std::string& path, const config::YamlNode& node, std::size_t index)
      : path_(path), node_(node), prefix_("faults[" + std::to_string(index) + "].") {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem, const std::string& value,
                         const std::string& bound) const {
    throw ConfigError(path_, prefix_ + key, problem, value, bound);
  }

  std::string text(const std::string& key, const std::string& fallback) const {
    const config::YamlNode n = node_[key];
    if (n.absent()) return fallback;
    if (!n.is_text()) fail(key, "is not a text", "", "a text");
    return n.text();
  }

  double number(const std::string& key, double fallback, double min, double max) const {
    const config::YamlNode n = node_[key];
    if (n.absent()) return fallback;
    if (!n.is_number()) fail(key, "is not a number", "", "a number");
    const double v = n.number();
    if (!std::isfinite(v) || v < min || v > max)
      fail(key, "is out of range", format_number(v), "[" + format_number(min) + ", " + format_number(max) + "]");
    return v;
  }

  const config::YamlNode& node() const { return node_; }

 private:
  const std::string& path_;
  config::YamlNode node_;
  std::string prefix_;
};

// Default rate per kind: a fault at rate 1 on every sample would only test one path of recovery.
double default_rate(FaultKind k) {
  switch (k) {
    case FaultKind::kByteCorruption:
      return 1e-3;
    case FaultKind::kFrameDrops:
      return 0.2;
    case FaultKind::kSpuriousBlobs:
    case FaultKind::kMissingDisk:
      return 0.5;
    default:
      return 1.0;
  }
}

Fault read_fault(const std::string& path, const config::YamlNode& node, std::size_t index) {
  const FaultReader r(path, node, index);
  if (!node.is_map()) r.fail("", "is not a map", "", "a map of the keys in simulation/docs/faults.md");
  const std::string kind_text = r.text("kind", "");
  if (kind_text.empty()) r.fail("kind", "is missing", "", "one of " + kind_list());
  const auto kind = parse_fault_kind(kind_text);
  if (!kind) r.fail("kind", "is not a fault kind", kind_text, "one of " + kind_list());
  const std::set<std::string> allowed = keys_of(*kind);
  for (const std::string& child : node.keys()) {
    if (allowed.count(child) == 0) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      r.fail(child, "is not a key of a " + kind_text + " fault", "", "one of " + list);
    }
  }
  Fault f;
  f.kind = *kind;
  f.name = r.text("name", kind_text + " " + std::to_string(index));
  if (f.name.empty() || f.name.size() > 64) r.fail("name", "has a bad length", f.name, "1..64 characters");
  f.start_s = r.number("start_s", 0.0, 0.0, 86400.0);
  f.duration_s = r.number("duration_s", 1.0, 0.05, 3600.0);
  const std::string optional = r.text("optional", "false");
  if (optional != "true" && optional != "false") r.fail("optional", "is not true or false", optional, "true or false");
  f.optional = optional == "true";
  if (is_camera_fault(f.kind)) {
    const std::string cam = r.text("camera", "left");
    if (cam != "left" && cam != "right") r.fail("camera", "is not a camera", cam, "left or right");
    f.camera = cam == "left" ? 0 : 1;
  }
  if (has_rate(f.kind)) {
    // Above 0.01 per byte nearly every frame is lost; the drop and blob rates are probabilities.
    const double max = f.kind == FaultKind::kByteCorruption ? 0.01 : 1.0;
    f.rate = r.number("rate", default_rate(f.kind), 0.0, max);
  }
  if (f.kind == FaultKind::kSun) {
    const std::string pos = r.text("position", "");
    if (pos != "upper" && pos != "middle" && pos != "lower")
      r.fail("position", pos.empty() ? "is missing" : "is not a sun position", pos, "upper, middle or lower");
    f.sun = parse_sun_position(pos);
  }
  if (changes_speed(f.kind)) {
    if (node["rpm_percent"].absent()) r.fail("rpm_percent", "is missing", "", "a number in [50, 150]");
    f.rpm_percent = r.number("rpm_percent", 100.0, 50.0, 150.0);
  }
  if (f.kind == FaultKind::kEstimationKilled) {
    const std::string b = r.text("backup", "no");
    if (b != "yes" && b != "no") r.fail("backup", "is not yes or no", b, "yes or no");
    f.with_backup = b == "yes";
  }
  return f;
}

}  // namespace

std::string_view fault_kind_name(FaultKind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::optional<FaultKind> parse_fault_kind(std::string_view text) {
  for (const auto& k : kKinds)
    if (k.name == text) return k.kind;
  return std::nullopt;
}

bool is_rig_fault(FaultKind kind) {
  return kind != FaultKind::kEstimationKilled && kind != FaultKind::kNetworkPartition;
}

std::string default_fault_plan_path() { return platform::data_file("simulation/fault_campaign.yaml").string(); }

FaultPlan load_fault_plan(const std::string& path) {
  const config::YamlFile fs = config::read_map_file(path, "period_s and faults");
  for (const std::string& name : fs.keys()) {
    if (name != "period_s" && name != "faults")
      throw ConfigError(path, name, "is not a key of a fault plan", "", "period_s or faults");
  }
  const config::YamlNode list = fs["faults"];
  if (!list.is_sequence() || list.size() == 0)
    throw ConfigError(path, "faults", "is missing or empty", "", "a list of at least one fault");
  if (list.size() > 256) throw ConfigError(path, "faults", "has too many faults", std::to_string(list.size()), "256");
  FaultPlan plan;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    plan.faults.push_back(read_fault(path, list[i], i));
    if (!names.insert(plan.faults.back().name).second)
      throw ConfigError(path, "faults[" + std::to_string(i) + "].name", "is not unique", plan.faults.back().name,
                        "a name no other fault has");
  }
  double last_end = 0.0;
  for (const auto& f : plan.faults) last_end = std::max(last_end, f.end_s());
  plan.period_s = last_end + 2.0;
  if (const config::YamlNode p = fs["period_s"]; !p.absent()) {
    if (!p.is_number()) throw ConfigError(path, "period_s", "is not a number", "", "a number");
    const double v = p.number();
    if (!std::isfinite(v) || v < last_end || v > 86400.0)
      throw ConfigError(path, "period_s", "is out of range", format_number(v),
                        "[" + format_number(last_end) + " (the last fault's end), 86400]");
    plan.period_s = v;
  }
  // The rotor speed is one profile: two speed faults at once would have no meaning.
  for (std::size_t i = 0; i < plan.faults.size(); ++i) {
    for (std::size_t j = i + 1; j < plan.faults.size(); ++j) {
      const Fault& a = plan.faults[i];
      const Fault& b = plan.faults[j];
      if (changes_speed(a.kind) && changes_speed(b.kind) && a.start_s < b.end_s() && b.start_s < a.end_s()) {
        throw ConfigError(
            path, "faults[" + std::to_string(j) + "].start_s", "overlaps another speed fault", format_number(b.start_s),
            "outside [" + format_number(a.start_s) + ", " + format_number(a.end_s()) + ") of '" + a.name + "'");
      }
    }
  }
  return plan;
}

std::vector<FaultOccurrence> occurrences_until(const FaultPlan& plan, double until_s) {
  std::vector<FaultOccurrence> out;
  if (plan.period_s <= 0.0) return out;
  for (std::uint64_t n = 0; static_cast<double>(n) * plan.period_s < until_s; ++n) {
    const double base = static_cast<double>(n) * plan.period_s;
    for (std::size_t i = 0; i < plan.faults.size(); ++i) {
      const Fault& f = plan.faults[i];
      if (base + f.start_s < until_s) out.push_back({i, n, base + f.start_s, base + f.end_s()});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FaultOccurrence& a, const FaultOccurrence& b) { return a.start_s < b.start_s; });
  return out;
}

ActiveBlobFaults blob_faults_at(const FaultPlan& plan, double t_s) {
  ActiveBlobFaults active;
  if (plan.period_s <= 0.0 || t_s < 0.0) return active;
  const double phase = std::fmod(t_s, plan.period_s);
  for (const auto& f : plan.faults) {
    if (phase < f.start_s || phase >= f.end_s()) continue;
    if (f.kind == FaultKind::kSpuriousBlobs) active.spurious = &f;
    if (f.kind == FaultKind::kMissingDisk) active.missing = &f;
    if (f.kind == FaultKind::kSun) active.sun = &f;
  }
  return active;
}

RotorSpeedProfile speed_profile(const FaultPlan& plan, double nominal_rpm, double until_s) {
  // Breakpoints of every speed fault occurrence, in time order; between them the nominal speed.
  struct Point {
    double t_s, rpm;
  };
  std::vector<Point> points;
  for (const auto& o : occurrences_until(plan, until_s)) {
    const Fault& f = plan.faults[o.index];
    if (!changes_speed(f.kind)) continue;
    const double target = nominal_rpm * f.rpm_percent / 100.0;
    constexpr double kStepS = 1e-6;  // a step: the next breakpoint 1 us later
    if (f.kind == FaultKind::kRpmStep) {
      points.push_back({o.start_s, nominal_rpm});
      points.push_back({o.start_s + kStepS, target});
      points.push_back({o.end_s, target});
      points.push_back({o.end_s + kStepS, nominal_rpm});
    } else {
      points.push_back({o.start_s, nominal_rpm});
      points.push_back({0.5 * (o.start_s + o.end_s), target});
      points.push_back({o.end_s, nominal_rpm});
    }
  }
  RotorSpeedProfile profile(nominal_rpm);
  double last = 0.0;  // the profile starts at t = 0 with the nominal speed
  for (const auto& p : points) {
    if (p.t_s <= last) continue;  // a fault ending exactly where the next begins: keep the first breakpoint
    profile.then(std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(p.t_s * 1e9))), p.rpm);
    last = p.t_s;
  }
  return profile;
}

}  // namespace rsms::simulation
