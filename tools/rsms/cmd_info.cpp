// rsms info FILE.sqlite: what a recording holds, like `ros2 bag info` (issue 21 item 6): schema version,
// recorder state, first and last arrival and the duration, rows per topic, and each session's identity (name,
// software, revision, triggers per revolution, nominal rpm, calibration and target). `--json FILE` writes the
// same as JSON. The file is opened read-only with the recording reader, which refuses a file that is not an
// RSMS recording or has another schema version, naming the file (tools/docs/inspect.md).
#include <cstdio>
#include <ctime>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tools/identity/text_digest.hpp"
#include "tools/json/json.hpp"
#include "tools/recording/recording_reader.hpp"
#include "tools/recording/recording_schema.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {
namespace {

struct InfoOptions {
  std::string file;
  std::optional<std::string> json_path;  // "-": standard output
  bool quiet = false;                    // no report on standard output
};

// The identity of a YAML text the session carries: its size, a digest that tells two texts apart, and the
// scalar keys that name it (image size of a calibration, pattern and lengths of a target).
struct TextIdentity {
  std::size_t bytes = 0;
  std::string digest;                                       // FNV-1a 64 of the text, 16 hex digits
  std::vector<std::pair<std::string, std::string>> fields;  // key, value as written; absent keys left out
};

struct SessionInfo {
  std::string name, software_version, source_revision;
  std::int64_t start_wall_time_ns = 0;
  int triggers_per_rev = 0;
  double nominal_rpm = 0.0;
  TextIdentity calibration, target, config;
};

struct TopicInfo {
  std::string name;
  std::uint64_t rows = 0;
  std::optional<std::int64_t> first_ns, last_ns;  // recv_time_ns, host steady clock
};

struct RecordingInfo {
  std::string file;
  std::map<std::string, std::string> meta;
  std::vector<TopicInfo> topics;
  std::optional<std::int64_t> first_ns, last_ns;
  std::vector<SessionInfo> sessions;

  std::uint64_t total_rows() const {
    std::uint64_t n = 0;
    for (const auto& t : topics) n += t.rows;
    return n;
  }
  double duration_s() const { return first_ns ? static_cast<double>(*last_ns - *first_ns) * 1e-9 : 0.0; }
  std::string meta_value(const std::string& key) const {
    const auto it = meta.find(key);
    return it == meta.end() ? std::string() : it->second;
  }
};

// The value of a top-level "key: value" line of an OpenCV FileStorage YAML text, quotes removed.
std::optional<std::string> yaml_scalar(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.starts_with(key + ":")) continue;
    std::string value = line.substr(key.size() + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    return value;
  }
  return std::nullopt;
}

TextIdentity identity_of(const std::string& text, std::initializer_list<const char*> keys) {
  TextIdentity id{text.size(), rsms::tools::text_digest(text), {}};
  for (const char* key : keys) {
    if (auto value = yaml_scalar(text, key)) id.fields.emplace_back(key, *value);
  }
  return id;
}

std::string utc_text(std::int64_t wall_ns) {
  const std::time_t seconds = static_cast<std::time_t>(wall_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The work: reads the recording. Throws RecordingError naming the file.
RecordingInfo run(const InfoOptions& options) {
  rec::RecordingReader reader(options.file);
  RecordingInfo info;
  info.file = options.file;
  info.meta = reader.meta();
  const auto rows = reader.row_counts();
  for (const rec::Topic topic : rec::kAllTopics) {
    TopicInfo t{std::string(rec::topic_name(topic)), rows[static_cast<std::size_t>(topic)], {}, {}};
    rec::Statement q(reader.database(),
                     "SELECT min(recv_time_ns), max(recv_time_ns) FROM " + std::string(rec::table_name(topic)));
    if (q.step() && t.rows > 0) {
      t.first_ns = q.column_int(0);
      t.last_ns = q.column_int(1);
      if (!info.first_ns || *t.first_ns < *info.first_ns) info.first_ns = t.first_ns;
      if (!info.last_ns || *t.last_ns > *info.last_ns) info.last_ns = t.last_ns;
    }
    info.topics.push_back(std::move(t));
  }
  reader.for_each(rec::Topic::kSessionConfiguration, [&](rec::Arrival&& a) {
    const auto& s = std::get<rsms::SessionConfiguration>(a.sample);
    SessionInfo session;
    session.name = s.session_name();
    session.software_version = s.software_version();
    session.source_revision = s.source_revision();
    session.start_wall_time_ns = s.start_wall_time_ns();
    session.triggers_per_rev = s.triggers_per_rev();
    session.nominal_rpm = s.nominal_rpm();
    session.calibration = identity_of(s.calibration_yaml(), {"image_width", "image_height"});
    session.target = identity_of(s.target_yaml(), {"pattern", "L1_mm", "L2_mm"});
    session.config = identity_of(s.config_yaml(), {});
    info.sessions.push_back(std::move(session));
    return true;
  });
  return info;
}

std::string fields_text(const TextIdentity& id) {
  std::string out;
  for (const auto& [key, value] : id.fields) out += key + " " + value + ", ";
  return out + std::to_string(id.bytes) + " bytes, digest " + id.digest;
}

void print_report(std::ostream& out, const RecordingInfo& info) {
  char number[64];
  out << "File:            " << info.file << "\n"
      << "Schema version:  " << info.meta_value("schema_version") << "\n"
      << "Recorder state:  " << info.meta_value("recorder_state")
      << (info.meta_value("recorder_state") == "closed" ? "" : " (not closed: the recorder was killed?)") << "\n"
      << "Created by:      " << info.meta_value("created_by");
  if (const auto wall = info.meta_value("created_wall_time_ns"); !wall.empty()) {
    out << " at " << utc_text(std::stoll(wall));
  }
  out << "\nDDS:             domain " << info.meta_value("dds_domain") << ", partition '"
      << info.meta_value("dds_partition") << "'\n";
  std::snprintf(number, sizeof number, "%.3f s", info.duration_s());
  out << "Duration:        " << number << "\n";
  out << "First arrival:   " << (info.first_ns ? std::to_string(*info.first_ns) + " ns" : "-") << "\n"
      << "Last arrival:    " << (info.last_ns ? std::to_string(*info.last_ns) + " ns" : "-")
      << " (host steady clock)\n";
  out << "Rows:            " << info.total_rows() << "\n";
  for (const auto& t : info.topics) {
    std::snprintf(number, sizeof number, "  %-22s %10llu", t.name.c_str(), static_cast<unsigned long long>(t.rows));
    out << number;
    if (t.first_ns && *t.last_ns > *t.first_ns && t.rows > 1) {
      std::snprintf(number, sizeof number, "  %.2f rows/s",
                    static_cast<double>(t.rows - 1) / (static_cast<double>(*t.last_ns - *t.first_ns) * 1e-9));
      out << number;
    }
    out << "\n";
  }
  out << "Sessions:        " << info.sessions.size() << "\n";
  for (const auto& s : info.sessions) {
    std::snprintf(number, sizeof number, "%.3f", s.nominal_rpm);
    out << "  " << s.name << ": rsms " << s.software_version << " (revision " << s.source_revision << "), started "
        << utc_text(s.start_wall_time_ns) << ", " << s.triggers_per_rev << " triggers/rev, nominal rpm " << number
        << "\n"
        << "    calibration: " << fields_text(s.calibration) << "\n"
        << "    target:      " << fields_text(s.target) << "\n"
        << "    config:      " << fields_text(s.config) << "\n";
  }
}

json::Json identity_json(const TextIdentity& id) {
  json::Json out = json::Json::object();
  for (const auto& [key, value] : id.fields) out[key] = value;
  out["bytes"] = id.bytes;
  out["digest"] = id.digest;
  return out;
}

json::Json optional_ns(const std::optional<std::int64_t>& ns) { return ns ? json::Json(*ns) : json::Json(nullptr); }

std::string report_json(const RecordingInfo& info) {
  json::Json meta = json::Json::object(), rows = json::Json::object(), topics = json::Json::array(),
             sessions = json::Json::array();
  for (const auto& [key, value] : info.meta) meta[key] = value;
  for (const auto& t : info.topics) {
    rows[t.name] = t.rows;
    topics.push_back(json::Json{{"name", t.name},
                                {"rows", t.rows},
                                {"first_recv_time_ns", optional_ns(t.first_ns)},
                                {"last_recv_time_ns", optional_ns(t.last_ns)}});
  }
  for (const auto& s : info.sessions) {
    sessions.push_back(json::Json{{"session_name", s.name},
                                  {"software_version", s.software_version},
                                  {"source_revision", s.source_revision},
                                  {"start_wall_time_ns", s.start_wall_time_ns},
                                  {"triggers_per_rev", s.triggers_per_rev},
                                  {"nominal_rpm", s.nominal_rpm},
                                  {"calibration", identity_json(s.calibration)},
                                  {"target", identity_json(s.target)},
                                  {"config", identity_json(s.config)}});
  }
  const json::Json report{{"file", info.file},
                          {"schema_version", info.meta_value("schema_version")},
                          {"meta", std::move(meta)},
                          {"duration_s", info.duration_s()},
                          {"first_recv_time_ns", optional_ns(info.first_ns)},
                          {"last_recv_time_ns", optional_ns(info.last_ns)},
                          {"rows_total", info.total_rows()},
                          {"rows", std::move(rows)},
                          {"topics", std::move(topics)},
                          {"sessions", std::move(sessions)}};
  return json::to_text(report, 1) + "\n";
}

InfoOptions parse(const std::vector<std::string>& args, std::optional<int>& exit_now) {
  po::options_description options("Options");
  options.add_options()("file", po::value<std::string>()->required()->value_name("FILE.sqlite"),
                        "the recording (SQLite)");
  add_json_option(options, "also write the report as JSON to FILE ('-': standard output only)");
  add_quiet_option(options, "no report on standard output (with --json FILE: the file only)");
  po::positional_options_description positional;
  positional.add("file", 1);
  const auto parsed = parse_options(
      "info",
      "What a recording holds, like `ros2 bag info`: schema version, recorder state, first and last arrival\n"
      "and the duration, rows per topic, and each session's identity (name, software version and revision,\n"
      "triggers per revolution, nominal rpm, calibration and target: their key fields, size and FNV-1a digest).\n"
      "Exit 1 for a file that is not an RSMS recording or has another schema version (the message names it).",
      options, args, positional);
  exit_now = parsed.exit_now;
  if (exit_now) return {};
  InfoOptions o;
  o.file = parsed.values["file"].as<std::string>();
  if (parsed.values.count("json") != 0) o.json_path = parsed.values["json"].as<std::string>();
  o.quiet = given(parsed.values, "quiet");
  require_readable_file("FILE", o.file);
  return o;
}

}  // namespace

int run_info(const std::vector<std::string>& args) {
  std::optional<int> exit_now;
  const InfoOptions options = parse(args, exit_now);
  if (exit_now) return *exit_now;
  const RecordingInfo info = run(options);
  if (options.json_path && *options.json_path == "-") {
    std::cout << report_json(info);
    return kExitOk;
  }
  if (!options.quiet) print_report(std::cout, info);
  if (options.json_path) {
    std::ofstream json(*options.json_path);
    json << report_json(info);
    if (!json) {
      std::cerr << "rsms info: cannot write " << *options.json_path << "\n";
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace rsms::cli
