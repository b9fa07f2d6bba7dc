#include "tools/recording/reprocess.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>
#include <unordered_map>
#include <utility>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/recording/ordered_batch_pipeline.hpp"
#include "tools/recording/recording_writer.hpp"
#include "tools/recording/row_range_reader.hpp"
#include "tools/recording/text_format.hpp"

namespace rsms::recording {

void to_estimator_blobs(const std::vector<rsms::Blob>& blobs, std::vector<estimation::Blob>& out) {
  out.resize(blobs.size());
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    out[i].uv = Eigen::Vector2d(blobs[i].x_px(), blobs[i].y_px());
    out[i].area_px = blobs[i].area_px();
  }
}

std::vector<estimation::Blob> to_estimator_blobs(const std::vector<rsms::Blob>& blobs) {
  std::vector<estimation::Blob> out;
  to_estimator_blobs(blobs, out);
  return out;
}

namespace {

// The loaders read files (OpenCV FileStorage picks the format by the extension): the stored text goes to a
// private temporary .yaml file that is removed again at once.
template <typename Load>
auto load_from_text(const std::string& text, const std::string& what, Load load) {
  std::string name = (std::filesystem::temp_directory_path() / "rsms-reprocess-XXXXXX.yaml").string();
  const int fd = mkstemps(name.data(), 5);
  if (fd < 0) throw RecordingError(what + ": cannot create a temporary file");
  close(fd);
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } remove{name};
  {
    std::ofstream out(name, std::ios::binary);
    out << text;
    if (!out) throw RecordingError(what + ": cannot write a temporary file");
  }
  try {
    return load(name);
  } catch (const std::exception& e) {
    throw RecordingError(what + ": " + e.what());
  }
}

// NaN == NaN here: SQLite keeps no NaN payload, and a NaN angle is "no angle" whatever its bits.
// Bit comparison on purpose (not ==): -0.0 and 0.0 must differ, reprocessing is judged bit for bit.
bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::memcmp(&a, &b, sizeof a) == 0;  // NOLINT(bugprone-suspicious-memory-comparison)
}

std::uint64_t instance_key(std::uint16_t blade_id, std::uint64_t seq_no) {
  return (static_cast<std::uint64_t>(blade_id) << 48) ^ seq_no;
}

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::uint64_t digest_estimate(std::uint64_t h, std::uint16_t blade_id, std::uint64_t seq_no,
                              const estimation::SampleEstimate& e) {
  const auto status = static_cast<int>(e.status);
  h = fnv(h, &blade_id, sizeof blade_id);
  h = fnv(h, &seq_no, sizeof seq_no);
  h = fnv(h, &status, sizeof status);
  for (const double v : {e.angles.lag_deg, e.angles.flap_deg, e.angles.pitch_deg, e.t_mm.x(), e.t_mm.y(), e.t_mm.z(),
                         e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg, e.residual_mm}) {
    h = fnv(h, &v, sizeof v);
  }
  h = fnv(h, &e.disks_used, sizeof e.disks_used);
  return fnv(h, &e.dropped, sizeof e.dropped);
}

estimation::SampleEstimator estimator_from_session(RecordingReader& reader) {
  const auto sessions = reader.all<rsms::SessionConfiguration>();
  if (sessions.empty()) {
    throw RecordingError(reader.path() + ": no SessionConfiguration recorded: the calibration and target are unknown");
  }
  for (const auto& s : sessions) {
    if (s.calibration_yaml() != sessions.front().calibration_yaml() ||
        s.target_yaml() != sessions.front().target_yaml()) {
      throw RecordingError(reader.path() + ": the recording holds sessions with different calibrations or targets");
    }
  }
  const auto& session = sessions.front();
  estimation::StereoModel model;
  estimation::TargetModel target;
  if (session.calibration_yaml().find("focal_length_mm") != std::string::npos) {
    // `rsms run` on the virtual rig stores the rig description (simulation/config/virtual_rig.yaml) as its
    // calibration and "pattern / L1_mm / L2_mm" as its target: its estimation used the rig's exact stereo
    // model and the pattern's target at the rig's placement, which is what is rebuilt here.
    const auto rig = load_from_text(session.calibration_yaml(), reader.path() + ": session.calibration_yaml",
                                    [](const std::string& p) { return simulation::load_virtual_installation(p); });
    std::smatch pattern;
    static const std::regex kPattern(R"(pattern:\s*"?([ABC])\b)");
    if (!std::regex_search(session.target_yaml(), pattern, kPattern)) {
      throw RecordingError(reader.path() + ": session.target_yaml: no 'pattern: A|B|C' for the virtual rig");
    }
    model = rig.stereo;
    target = simulation::target_for(rig, estimation::parse_pattern(pattern[1].str()));
  } else {
    model = load_from_text(session.calibration_yaml(), reader.path() + ": session.calibration_yaml",
                           [](const std::string& p) { return estimation::load_calibration(p); });
    target = load_from_text(session.target_yaml(), reader.path() + ": session.target_yaml",
                            [](const std::string& p) { return estimation::load_target(p); });
  }
  try {
    return estimation::SampleEstimator(model, target);
  } catch (const std::exception& e) {
    throw RecordingError(reader.path() + ": session calibration and target: " + e.what());
  }
}

ReprocessResult reprocess_recording(RecordingReader& reader, bool keep_results, unsigned workers) {
  const estimation::SampleEstimator estimator = estimator_from_session(reader);
  // The StereoCentroids rows in rec_seq ranges (see below), fixed here before `reader` goes to the thread
  // reading the BladeState. 512 rows are about 2 ms of estimation: handing a range over (a wake-up, a new
  // read transaction, a B-tree seek) is small beside that, and the last range leaves a core idle at most that
  // long. rsms_replay_bench: 3-4 ms less CPU per 20,000 samples than ranges of 128 rows.
  constexpr std::int64_t kRowsPerRange = 512;
  const std::vector<RowRange> ranges = row_ranges(reader.database(), Topic::kStereoCentroids, kRowsPerRange);

  // What was recorded, by (blade, seq_no): status and angles, from the typed columns (a REAL column holds
  // the double's exact bits; NULL is NaN), which is several times cheaper than decoding every BladeState. Read
  // on a thread and a connection of its own while the first ranges are estimated; the comparisons wait for
  // it, but nothing else does (see `compare_when_read`).
  struct Recorded {
    std::string status;
    std::array<double, 3> angles;
  };
  using RecordedMap = std::unordered_map<std::uint64_t, Recorded>;
  std::future<RecordedMap> recorded_reading = std::async(std::launch::async, [path = reader.path()] {
    RecordingReader own = open_for_one_pass(path);
    RecordedMap out;
    {
      Statement count(own.database(), "SELECT count(*) FROM blade_state");
      if (count.step()) out.reserve(static_cast<std::size_t>(count.column_int(0)));
    }
    Statement q(own.database(), "SELECT blade_id, seq_no, status, lag_deg, flap_deg, pitch_deg FROM blade_state");
    auto real = [&q](int c) { return q.column_type(c) == SQLITE_NULL ? std::nan("") : q.column_double(c); };
    while (q.step()) {
      out[instance_key(static_cast<std::uint16_t>(q.column_int(0)), static_cast<std::uint64_t>(q.column_int(1)))] =
          Recorded{q.column_text(2), {real(3), real(4), real(5)}};
    }
    return out;
  });
  std::optional<RecordedMap> recorded_map;
  const auto recorded = [&]() -> const RecordedMap& {
    if (!recorded_map) recorded_map = recorded_reading.get();
    return *recorded_map;
  };

  // Reading, decoding and estimating run on `workers` threads, each on rec_seq ranges of the StereoCentroids
  // table with a reader of its own; the comparison runs here, in the order of the rows: each estimate is a
  // pure function of its sample, so the results are those of a sequential loop whatever the number of threads.
  // A single reading thread feeding the estimating ones made the second core worth only 1.23x (LLR-REC-011's
  // review): reading and decoding a row cost about a third of estimating it, all of it on one thread. The
  // ranges are fixed before any is read, so rows that a recorder still writing appends meanwhile are not
  // read (neither were they by the single reader, whose snapshot was taken at its first row).
  //
  // An estimating thread's own reader and buffers, taken for one range and put back: at most `workers` exist.
  struct Worker {
    explicit Worker(const std::string& path) : rows(path) {}
    RowRangeReader<rsms::StereoCentroids> rows;
    std::vector<estimation::Blob> left, right;  // reused: no allocation per sample
  };
  std::mutex idle_mutex;
  std::vector<std::unique_ptr<Worker>> idle;
  using Pipeline = OrderedBatchPipeline<RowRange, std::vector<ReprocessedSample>>;
  const auto produce = [&ranges](const Pipeline::Push& push) {
    for (const RowRange& range : ranges) {
      if (!push(RowRange(range))) return;
    }
  };
  const auto estimate = [&](RowRange&& range) {
    std::unique_ptr<Worker> worker;
    {
      const std::lock_guard lock(idle_mutex);
      if (!idle.empty()) {
        worker = std::move(idle.back());
        idle.pop_back();
      }
    }
    if (!worker) worker = std::make_unique<Worker>(reader.path());
    std::vector<ReprocessedSample> out;
    // About kRowsPerRange rows; no range holds more rows than rec_seq numbers.
    out.reserve(static_cast<std::size_t>(std::min<std::int64_t>(range.last - range.first, 2 * kRowsPerRange)));
    try {
      worker->rows.for_each(range, [&](const rsms::StereoCentroids& c) {
        ReprocessedSample& s = out.emplace_back();
        s.blade_id = c.blade_id();
        s.seq_no = c.seq_no();
        if (!c.complete() || !c.left().received() || !c.right().received()) return;
        to_estimator_blobs(c.left().blobs(), worker->left);
        to_estimator_blobs(c.right().blobs(), worker->right);
        s.estimated = true;
        s.estimate = estimator.estimate(worker->left, worker->right);
      });
    } catch (const RecordingError&) {
      throw;
    } catch (const std::exception& e) {  // e.g. out of memory: name the file
      throw RecordingError(reader.path() + ": " + e.what());
    }
    const std::lock_guard lock(idle_mutex);
    idle.push_back(std::move(worker));
    return out;
  };

  ReprocessResult result;
  result.digest = 14695981039346656037ULL;
  // What an estimate is compared with the recording by.
  struct Comparand {
    std::uint16_t blade_id;
    std::uint64_t seq_no;
    estimation::SampleStatus status;
    estimation::BladeAngles angles;
  };
  const auto compare_with_recorded = [&](const Comparand& c) {
    const auto found = recorded().find(instance_key(c.blade_id, c.seq_no));
    if (found == recorded().end()) return;
    const Recorded& r = found->second;
    ++result.compared;
    // An INVALID sample's angles must not be used, and the estimation stage publishes them as NaN: for
    // INVALID the status is what must agree.
    const bool invalid = c.status == estimation::SampleStatus::kInvalid;
    const bool same =
        r.status == estimation::to_string(c.status) &&
        (invalid || (same_bits(r.angles[0], c.angles.lag_deg) && same_bits(r.angles[1], c.angles.flap_deg) &&
                     same_bits(r.angles[2], c.angles.pitch_deg)));
    if (same) {
      ++result.identical;
    } else {
      ++result.differing;
      if (result.first_differences.size() < 5) {
        result.first_differences.push_back("blade " + std::to_string(c.blade_id) + " seq " + std::to_string(c.seq_no) +
                                           ": recorded " + r.status + " flap " + format_double(r.angles[1]) +
                                           ", reprocessed " + estimation::to_string(c.status) + " flap " +
                                           format_double(c.angles.flap_deg));
      }
    }
  };
  // Until the recorded BladeState are read, the comparands wait here (in order, so the first differences
  // are still the first): neither the estimating threads nor the digest and the counts wait for the
  // comparison. Past kMaxNotYetCompared (a few MB) the comparison does wait, which bounds the memory.
  constexpr std::size_t kMaxNotYetCompared = 1 << 16;
  std::vector<Comparand> not_yet_compared;
  const auto compare_when_read = [&](const Comparand& c) {
    if (!recorded_map && not_yet_compared.size() < kMaxNotYetCompared &&
        recorded_reading.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      not_yet_compared.push_back(c);
      return;
    }
    for (const Comparand& waiting : not_yet_compared) compare_with_recorded(waiting);
    not_yet_compared = {};
    compare_with_recorded(c);
  };
  auto compare = [&](ReprocessedSample&& out) {
    ++result.samples;
    if (!out.estimated) {
      ++result.incomplete;
      if (keep_results) result.results.push_back(std::move(out));
      return;
    }
    ++result.estimated;
    ++result.by_status[static_cast<std::size_t>(out.estimate.status)];
    result.digest = digest_estimate(result.digest, out.blade_id, out.seq_no, out.estimate);
    compare_when_read({out.blade_id, out.seq_no, out.estimate.status, out.estimate.angles});
    if (keep_results) result.results.push_back(std::move(out));
  };
  Pipeline::run(
      produce, estimate,
      [&compare](std::vector<ReprocessedSample>&& batch) {
        for (auto& s : batch) compare(std::move(s));
      },
      workers == 0 ? std::max(1u, std::thread::hardware_concurrency()) : workers, 8);
  // The comparands still waiting; and a recording without samples: its BladeState table must still have
  // been readable.
  for (const Comparand& waiting : not_yet_compared) compare_with_recorded(waiting);
  recorded();
  return result;
}

}  // namespace rsms::recording
