// rsms topic list | echo TOPIC | hz TOPIC: the RSMS topics live on the bus, like `ros2 topic` (issue 21 item 6).
//   list  the RSMS topics that have writers on the domain and partition (name, type, writers), after --wait S;
//   echo  the samples of one topic as they arrive: the columns of its recording table (tools/docs/recording.md,
//         the same as `rsms export`), as text, --csv or --jsonl; --count N, --duration S;
//   hz    the measured rate of one topic (samples/s, min/max/mean period over a window), compared with the
//         deadline of the topic's RSMS reader profile; --duration S.
// Every reader is the topic's own (platform/dds/typed_reader.hpp, the RSMS reader profile). Its handler runs on a
// Fast DDS thread and only stamps and queues the sample; formatting and printing happen on the main thread.
// Samples are rendered through the recorder's own table writer (a scratch recording in a temporary folder), so
// echo shows exactly the columns, units and number formats a recording stores. Data to stdout, notes to stderr.
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <sqlite3.h>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "tools/recording/csv_export.hpp"
#include "tools/recording/recorder.hpp"
#include "tools/recording/recording_writer.hpp"
#include "tools/recording/text_format.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_topic_stop_signal(int signal) { g_stop_signal = signal; }

enum class Action { kList, kEcho, kHz };
enum class Format { kText, kCsv, kJsonl };

struct TopicOptions {
  Action action = Action::kList;
  rec::Topic topic = rec::Topic::kBladeState;  // echo, hz
  double wait_s = 2.0;                         // list
  double duration_s = 0.0;                     // echo (0: until Ctrl-C or --count), hz
  std::optional<std::uint64_t> count;          // echo
  Format format = Format::kText;               // echo
  std::size_t window = 1000;                   // hz: periods the statistics cover
  bool quiet = false;                          // hz: no line a second
  dds::ParticipantOptions dds;
};

// Calls f.template operator()<PubSubType>(spec) with the type and topic spec of `topic`.
template <typename F>
decltype(auto) with_topic(rec::Topic topic, F&& f) {
  switch (topic) {
    case rec::Topic::kStereoCentroids:
      return f.template operator()<rsms::StereoCentroidsPubSubType>(dds::kStereoCentroidsTopic);
    case rec::Topic::kBladeState:
      return f.template operator()<rsms::BladeStatePubSubType>(dds::kBladeStateTopic);
    case rec::Topic::kRotorHarmonics:
      return f.template operator()<rsms::RotorHarmonicsPubSubType>(dds::kRotorHarmonicsTopic);
    case rec::Topic::kHealthStatus:
      return f.template operator()<rsms::HealthStatusPubSubType>(dds::kHealthStatusTopic);
    case rec::Topic::kSessionConfiguration:
      break;
  }
  return f.template operator()<rsms::SessionConfigurationPubSubType>(dds::kSessionConfigurationTopic);
}

std::string topic_dds_name(rec::Topic topic) {
  return with_topic(topic, []<typename P>(const dds::TopicSpec& spec) { return std::string(spec.topic_name); });
}

// "BladeState" or "rsms/BladeState" -> the topic; UsageError naming the value otherwise.
rec::Topic parse_topic(const std::string& name) {
  std::string known;
  for (const rec::Topic topic : rec::kAllTopics) {
    if (name == rec::topic_name(topic) || name == topic_dds_name(topic)) return topic;
    known += (known.empty() ? "" : ", ") + topic_dds_name(topic);
  }
  throw UsageError{"unknown topic '" + name + "' (the RSMS topics: " + known + ")"};
}

// Arrivals handed over from the Fast DDS threads: a short lock, a notification, nothing else there.
class ArrivalQueue {
 public:
  void push(rec::Arrival&& a) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(a));
    }
    ready_.notify_one();
  }
  // Everything queued so far, after waiting at most `bound` for something to arrive.
  std::deque<rec::Arrival> take(std::chrono::milliseconds bound) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, bound, [&] { return !queue_.empty(); });
    return std::exchange(queue_, {});
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<rec::Arrival> queue_;
};

// One topic's reader behind a type-erased handle (the readers of `list` have five types). Destroyed before
// the participant that owns its topic: keep it in a scope inside the participant's.
struct AnyReader {
  std::shared_ptr<void> reader;
  std::function<int()> matched_writers;
  std::string type_name;
};

AnyReader make_reader(dds::DdsParticipant& participant, rec::Topic topic, ArrivalQueue* queue) {
  return with_topic(topic, [&]<typename P>(const dds::TopicSpec& spec) {
    typename dds::TypedReader<P>::Handlers handlers;
    if (queue != nullptr) {
      handlers.on_sample = [queue](typename P::type&& sample) {
        queue->push(rec::Arrival{rec::steady_now_ns(), rec::RecordedSample(std::move(sample))});
      };
    }
    auto reader = std::make_shared<dds::TypedReader<P>>(participant, spec, std::move(handlers));
    P type;
    return AnyReader{reader, [reader] { return reader->matched_writers(); }, type.getName()};
  });
}

// The deadline period of the topic's RSMS reader profile, in ns; nothing when it is infinite.
std::optional<std::int64_t> reader_deadline_ns(dds::DdsParticipant& participant, rec::Topic topic) {
  const dds::TopicSpec spec = with_topic(topic, []<typename P>(const dds::TopicSpec& s) { return s; });
  eprosima::fastdds::dds::DataReaderQos qos;
  if (participant.subscriber()->get_datareader_qos_from_profile(spec.reader_profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw dds::DdsError(std::string("no DDS reader profile '") + spec.reader_profile + "'");
  }
  const auto& period = qos.deadline().period;
  if (period == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<std::int64_t>(period.seconds) * 1'000'000'000 + period.nanosec;
}

// A sample as the typed columns of its recording table: written by the recorder's RecordingWriter into a scratch
// recording and read back. Rows are printed as text, CSV (RFC 4180 fields, reals with 17 digits, empty for
// NaN, as `rsms export`) or one JSON object per line (JSON columns embedded, NaN as null).
class RowPrinter {
 public:
  RowPrinter(rec::Topic topic, Format format) : topic_(topic), format_(format) { reopen(); }
  ~RowPrinter() { remove_scratch(); }
  RowPrinter(const RowPrinter&) = delete;
  RowPrinter& operator=(const RowPrinter&) = delete;

  std::string print(const rec::Arrival& arrival) {
    if (rows_ >= kRowsPerScratch) reopen();  // bounded scratch space however long echo runs
    writer_->append(arrival, 0);
    writer_->commit();
    ++rows_;
    rec::Statement& q = *select_;
    q.reset();
    if (!q.step()) throw rec::RecordingError(path_ + ": the sample just written is not there");
    std::string out;
    if (format_ == Format::kCsv && !header_done_) {
      for (const int c : columns_) out += (out.empty() ? "" : ",") + q.column_name(c);
      out += "\n";
      header_done_ = true;
    }
    std::string line;
    for (std::size_t i = 0; i < columns_.size(); ++i) line += field(q, columns_[i], i == 0);
    if (format_ == Format::kJsonl) line = "{" + line + "}";
    if (format_ == Format::kText) line += "---";
    return out + line + "\n";
  }

 private:
  static constexpr std::uint64_t kRowsPerScratch = 10000;

  std::string field(rec::Statement& q, int c, bool first) {
    const std::string name = q.column_name(c);
    const int type = q.column_type(c);
    std::string value;
    if (format_ == Format::kJsonl) {
      if (type == SQLITE_NULL) {
        value = "null";
      } else if (type == SQLITE_INTEGER) {
        value = std::to_string(q.column_int(c));
      } else if (type == SQLITE_FLOAT) {
        value = rec::json_number(q.column_double(c));
      } else {
        value = q.column_text(c);
        const bool json_column = name.ends_with("_blobs") || name.ends_with("_harmonics") || name == "counters";
        if (!json_column) value = rec::json_string(value);
      }
      return (first ? "" : ", ") + rec::json_string(name) + ": " + value;
    }
    if (type == SQLITE_INTEGER) {
      value = std::to_string(q.column_int(c));
    } else if (type == SQLITE_FLOAT) {
      value = rec::format_double(q.column_double(c));
    } else if (type != SQLITE_NULL) {
      value = q.column_text(c);
    } else if (format_ == Format::kText) {
      value = "nan";
    }
    if (format_ == Format::kCsv) return (first ? "" : ",") + rec::csv_field(value);
    return name + ": " + value + "\n";
  }

  void reopen() {
    select_.reset();
    reader_db_.reset();
    writer_.reset();
    remove_scratch();
    char dir[] = "/tmp/rsms-topic-echo-XXXXXX";
    if (mkdtemp(dir) == nullptr) throw std::runtime_error("cannot create a scratch folder in /tmp");
    dir_ = dir;
    path_ = dir_ + "/scratch.sqlite";
    writer_ = std::make_unique<rec::RecordingWriter>(path_, rec::WriterOptions{});
    reader_db_ = std::make_unique<rec::Database>(path_, rec::Database::Mode::kReadOnly);
    select_ = std::make_unique<rec::Statement>(
        *reader_db_, "SELECT * FROM " + std::string(rec::table_name(topic_)) + " ORDER BY rec_seq DESC LIMIT 1");
    columns_.clear();
    for (int c = 0; c < select_->column_count(); ++c) {
      const std::string name = select_->column_name(c);
      if (name != "cdr" && name != "rec_seq") columns_.push_back(c);  // rec_seq: the scratch file's own order
    }
    rows_ = 0;
  }
  void remove_scratch() {
    if (dir_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    dir_.clear();
  }

  rec::Topic topic_;
  Format format_;
  std::string dir_, path_;
  std::unique_ptr<rec::RecordingWriter> writer_;
  std::unique_ptr<rec::Database> reader_db_;
  std::unique_ptr<rec::Statement> select_;
  std::vector<int> columns_;
  std::uint64_t rows_ = 0;
  bool header_done_ = false;
};

Clock::time_point end_after(double seconds) {
  if (seconds <= 0) return Clock::time_point::max();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

std::string where(const TopicOptions& o) {
  return "domain " + std::to_string(o.dds.domain_id) + security_note(o.dds) +
         (o.dds.partition.empty() ? "" : ", partition '" + o.dds.partition + "'");
}

// list: readers on every RSMS topic; after the wait, the topics with writers.
int run_list(const TopicOptions& o) {
  dds::DdsParticipant participant(o.dds);
  std::vector<std::pair<rec::Topic, AnyReader>> readers;
  for (const rec::Topic topic : rec::kAllTopics) readers.emplace_back(topic, make_reader(participant, topic, nullptr));
  std::cerr << "rsms topic list: discovering on " << where(o) << " for " << o.wait_s << " s" << std::endl;
  const auto end = end_after(o.wait_s);
  while (g_stop_signal == 0 && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  int listed = 0;
  char line[160];
  for (const auto& [topic, reader] : readers) {
    const int writers = reader.matched_writers();
    if (writers <= 0) continue;
    if (listed++ == 0) {
      std::snprintf(line, sizeof line, "%-28s %-28s %s\n", "topic", "type", "writers");
      std::cout << line;
    }
    std::snprintf(line, sizeof line, "%-28s %-28s %d\n", topic_dds_name(topic).c_str(), reader.type_name.c_str(),
                  writers);
    std::cout << line;
  }
  std::cout.flush();
  if (listed == 0) std::cerr << "rsms topic list: no RSMS topic has a writer on " << where(o) << std::endl;
  return listed > 0 ? kExitOk : kExitFailure;
}

// echo: one topic's samples, as they arrive, until --count, --duration or a signal.
int run_echo(const TopicOptions& o) {
  RowPrinter printer(o.topic, o.format);
  ArrivalQueue queue;
  dds::DdsParticipant participant(o.dds);
  std::uint64_t printed = 0;
  {
    const AnyReader reader = make_reader(participant, o.topic, &queue);
    std::cerr << "rsms topic echo: " << topic_dds_name(o.topic) << " on " << where(o) << std::endl;
    const auto end = end_after(o.duration_s);
    while (g_stop_signal == 0 && Clock::now() < end && (!o.count || printed < *o.count)) {
      for (const auto& arrival : queue.take(std::chrono::milliseconds(50))) {
        if (o.count && printed >= *o.count) break;
        std::cout << printer.print(arrival) << std::flush;
        ++printed;
      }
    }
  }  // the reader goes before the participant
  std::cerr << "rsms topic echo: " << printed << " samples" << std::endl;
  return printed > 0 ? kExitOk : kExitFailure;
}

struct RateWindow {
  std::deque<std::int64_t> times_ns;  // arrival times, at most window + 1
  std::uint64_t total = 0;

  void add(std::int64_t t, std::size_t window) {
    times_ns.push_back(t);
    ++total;
    while (times_ns.size() > window + 1) times_ns.pop_front();
  }
  // "rate 35.00 samples/s, period min 27.10 max 29.80 mean 28.57 ms over 34 periods"; max period in ns.
  std::string text(std::int64_t& max_period_ns) const {
    std::int64_t lo = INT64_MAX, hi = 0;
    for (std::size_t i = 1; i < times_ns.size(); ++i) {
      lo = std::min(lo, times_ns[i] - times_ns[i - 1]);
      hi = std::max(hi, times_ns[i] - times_ns[i - 1]);
    }
    const auto periods = times_ns.size() - 1;
    const double mean_ns = static_cast<double>(times_ns.back() - times_ns.front()) / static_cast<double>(periods);
    max_period_ns = hi;
    char out[200];
    std::snprintf(out, sizeof out,
                  "rate %.2f samples/s, period min %.2f max %.2f mean %.2f ms over %zu periods (%llu samples)",
                  1e9 / mean_ns, static_cast<double>(lo) * 1e-6, static_cast<double>(hi) * 1e-6, mean_ns * 1e-6,
                  periods, static_cast<unsigned long long>(total));
    return out;
  }
};

// hz: one topic's arrival rate, a line a second and a summary against the profile's deadline.
int run_hz(const TopicOptions& o) {
  ArrivalQueue queue;
  dds::DdsParticipant participant(o.dds);
  const auto deadline_ns = reader_deadline_ns(participant, o.topic);
  RateWindow window;
  {
    const AnyReader reader = make_reader(participant, o.topic, &queue);
    std::cerr << "rsms topic hz: " << topic_dds_name(o.topic) << " on " << where(o) << " for " << o.duration_s << " s"
              << std::endl;
    const auto end = end_after(o.duration_s);
    auto next_line = Clock::now() + std::chrono::seconds(1);
    while (g_stop_signal == 0 && Clock::now() < end) {
      for (const auto& arrival : queue.take(std::chrono::milliseconds(50))) window.add(arrival.recv_time_ns, o.window);
      if (Clock::now() >= next_line) {
        next_line += std::chrono::seconds(1);
        std::int64_t max_ns = 0;
        if (window.times_ns.size() >= 2 && !o.quiet) std::cout << window.text(max_ns) << std::endl;
      }
    }
  }
  const std::string topic = topic_dds_name(o.topic);
  if (window.times_ns.size() < 2) {
    std::cout << "rsms topic hz: " << topic << ": " << window.total << " samples, too few for a rate" << std::endl;
    return kExitFailure;
  }
  std::int64_t max_ns = 0;
  std::cout << "rsms topic hz: " << topic << ": " << window.text(max_ns);
  const std::string profile =
      with_topic(o.topic, []<typename P>(const dds::TopicSpec& s) { return std::string(s.reader_profile); });
  char verdict[160];
  if (!deadline_ns) {
    std::snprintf(verdict, sizeof verdict, "; no deadline in %s", profile.c_str());
  } else {
    std::snprintf(verdict, sizeof verdict, "; deadline %.2f ms (%s): max period %s",
                  static_cast<double>(*deadline_ns) * 1e-6, profile.c_str(),
                  max_ns <= *deadline_ns ? "within the deadline" : "EXCEEDS the deadline");
  }
  std::cout << verdict << std::endl;
  return kExitOk;
}

TopicOptions parse(const std::vector<std::string>& args, std::optional<int>& exit_now) {
  po::options_description options("Options");
  options.add_options()("action", po::value<std::string>()->required()->value_name("list|echo|hz"), "list, echo or hz")(
      "topic", po::value<std::string>()->value_name("TOPIC"),
      "the topic of echo and hz: BladeState or rsms/BladeState, ...")(
      "wait", po::value<double>()->default_value(2.0)->value_name("S"), "list: seconds of discovery before listing")(
      "duration", po::value<double>()->value_name("S"),
      "echo: stop after S seconds (default: until Ctrl-C); hz: measure for S s (5)")(
      "count", po::value<std::uint64_t>()->value_name("N"), "echo: stop after N samples")(
      "csv", "echo: CSV, a header line first")("jsonl", "echo: one JSON object per line")(
      "window", po::value<std::size_t>()->default_value(1000)->value_name("N"),
      "hz: the statistics cover the last N periods");
  add_quiet_option(options, "hz: no line a second (the summary only)");
  add_dds_options(options, "recorder");
  po::positional_options_description positional;
  positional.add("action", 1).add("topic", 1);
  const auto parsed = parse_options(
      "topic",
      "The RSMS topics live on DDS, like `ros2 topic`:\n"
      "  rsms topic list [--wait S]      the topics with writers (name, type, writers), after S s (default 2);\n"
      "                                  exit 1 when none has a writer\n"
      "  rsms topic echo TOPIC [--csv|--jsonl] [--count N] [--duration S]\n"
      "                                  each sample as it arrives: the columns of its recording table\n"
      "                                  (tools/docs/recording.md); exit 1 when none arrived\n"
      "  rsms topic hz TOPIC [--duration S] [--window N]\n"
      "                                  the measured rate and min/max/mean period, a line a second, then the\n"
      "                                  summary against the deadline of the topic's RSMS reader profile\n"
      "TOPIC: StereoCentroids, BladeState, RotorHarmonics, HealthStatus, SessionConfiguration (or rsms/NAME).",
      options, args, positional);
  exit_now = parsed.exit_now;
  if (exit_now) return {};
  const auto& vm = parsed.values;
  TopicOptions o;
  const std::string action = vm["action"].as<std::string>();
  if (action == "list") {
    o.action = Action::kList;
  } else if (action == "echo") {
    o.action = Action::kEcho;
  } else if (action == "hz") {
    o.action = Action::kHz;
  } else {
    throw UsageError{"unknown action '" + action + "' (list, echo or hz)"};
  }
  if (o.action == Action::kList && vm.count("topic") != 0) {
    throw UsageError{"list takes no topic (got '" + vm["topic"].as<std::string>() + "')"};
  }
  if (o.action != Action::kList) {
    if (vm.count("topic") == 0) throw UsageError{action + " needs a TOPIC"};
    o.topic = parse_topic(vm["topic"].as<std::string>());
  }
  // Options of another action are refused, naming them.
  const auto only_for = [&](const char* option, Action allowed, const char* allowed_name) {
    if (vm.count(option) != 0 && !vm[option].defaulted() && o.action != allowed) {
      throw UsageError{std::string("--") + option + " goes with " + allowed_name + " only"};
    }
  };
  only_for("wait", Action::kList, "list");
  only_for("count", Action::kEcho, "echo");
  only_for("csv", Action::kEcho, "echo");
  only_for("jsonl", Action::kEcho, "echo");
  only_for("window", Action::kHz, "hz");
  only_for("quiet", Action::kHz, "hz");
  if (o.action == Action::kList && vm.count("duration") != 0) throw UsageError{"--duration goes with echo and hz"};
  if (vm.count("csv") != 0 && vm.count("jsonl") != 0) throw UsageError{"--csv and --jsonl exclude each other"};
  o.format = vm.count("csv") != 0 ? Format::kCsv : vm.count("jsonl") != 0 ? Format::kJsonl : Format::kText;
  o.wait_s = vm["wait"].as<double>();
  if (!(o.wait_s >= 0)) throw UsageError{"--wait must be >= 0"};
  o.duration_s = vm.count("duration") != 0 ? vm["duration"].as<double>() : (o.action == Action::kHz ? 5.0 : 0.0);
  if (vm.count("duration") != 0 && !(o.duration_s > 0)) throw UsageError{"--duration must be positive"};
  if (vm.count("count") != 0) {
    o.count = vm["count"].as<std::uint64_t>();
    if (*o.count == 0) throw UsageError{"--count must be positive"};
  }
  o.window = vm["window"].as<std::size_t>();
  o.quiet = given(vm, "quiet");
  if (o.window < 1) throw UsageError{"--window must be positive"};
  o.dds = dds_participant_options(vm, "rsms-topic-" + action);
  return o;
}

}  // namespace

int run_topic(const std::vector<std::string>& args) {
  std::optional<int> exit_now;
  const TopicOptions options = parse(args, exit_now);
  if (exit_now) return *exit_now;
  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_topic_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  switch (options.action) {
    case Action::kList:
      return run_list(options);
    case Action::kEcho:
      return run_echo(options);
    case Action::kHz:
      break;
  }
  return run_hz(options);
}

}  // namespace rsms::cli
