// rsms_replay_bench: how fast a recording is read back and reprocessed (issue 6 numbers, LLR-REC-011),
// each against a peer measured in the same run:
//   rows read:   RecordingReader (SELECT + CDR decode into samples)  vs  a bare SQLite SELECT of the same rows
//   reprocess:   reprocess_recording (read + decode + estimate + compare) vs  the bare estimator on blobs in memory
// The recording is made at start in a temporary directory: 20,000 StereoCentroids (about 10 minutes at
// 35 Hz) projected by the virtual installation at poses of a trimmed-flight revolution, with noise, each with
// the BladeState the estimator gives for it. items_per_second is samples (rows) per second of wall-clock
// time (UseRealTime: reprocessing reads and estimates on other threads, which a main-thread CPU timer would not
// see; its counter process_cpu_ms is the CPU time of every thread per iteration, which on a loaded machine
// says more about the cost than the real time).
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/recording/recording_reader.hpp"
#include "tools/recording/recording_writer.hpp"
#include "tools/recording/reprocess.hpp"

namespace est = rsms::estimation;
namespace rec = rsms::recording;

namespace {

constexpr int kSamples = 20000;
constexpr int kDistinctPoses = 700;  // 100 revolutions of 7 triggers; repeated with new seq_no

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Fixture {
  std::filesystem::path dir;
  std::string path;
  std::vector<std::vector<est::Blob>> left, right;  // the same samples in memory, for the bare estimator
  std::unique_ptr<est::SampleEstimator> estimator;

  Fixture() {
    dir = std::filesystem::temp_directory_path() / ("rsms-replay-bench-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    path = (dir / "bench.sqlite").string();
    const auto rig = rsms::simulation::default_virtual_installation();
    const auto target = rsms::simulation::target_for(rig, est::Pattern::C);
    est::save_calibration((dir / "calib.yaml").string(), rig.stereo);
    est::save_target((dir / "target.yaml").string(), target);
    estimator = std::make_unique<est::SampleEstimator>(rig.stereo, target);
    const rsms::simulation::CentroidProjector projector(rig.stereo, target);

    std::vector<rsms::StereoCentroids> poses;
    for (int i = 0; i < kDistinctPoses; ++i) {
      const double psi = 2.0 * M_PI * i / 7.0;
      const auto R = rsms::simulation::blade_rotation(2.0 * std::cos(psi), 5.0 + 3.0 * std::sin(psi),
                                                      -4.0 + 5.0 * std::cos(psi + 0.3));
      rsms::simulation::ProjectionOptions options;
      options.noise_sigma_px = 0.05;
      options.seed = static_cast<std::uint64_t>(i + 1);
      const auto sim = projector.project(R, Eigen::Vector3d(0.1, 0.0, -0.2), options);
      rsms::StereoCentroids c;
      c.triggers_per_rev(7);
      c.complete(true);
      c.left().received(true);
      c.right().received(true);
      for (const auto* camera : {&sim.left, &sim.right}) {
        auto& blobs = camera == &sim.left ? c.left().blobs() : c.right().blobs();
        for (const auto& b : camera->blobs) {
          rsms::Blob blob;
          blob.x_px(static_cast<float>(b.uv.x()));
          blob.y_px(static_cast<float>(b.uv.y()));
          blob.area_px(static_cast<float>(b.area_px));
          blobs.push_back(blob);
        }
      }
      poses.push_back(c);
    }
    rec::RecordingWriter writer(path, {});
    std::int64_t t = 0;
    rsms::SessionConfiguration session;
    session.calibration_yaml(read_text((dir / "calib.yaml").string()));
    session.target_yaml(read_text((dir / "target.yaml").string()));
    writer.append({t, session}, t);
    for (int i = 0; i < kSamples; ++i) {
      rsms::StereoCentroids c = poses[static_cast<std::size_t>(i % kDistinctPoses)];
      c.seq_no(static_cast<std::uint64_t>(i));
      c.k(static_cast<std::uint16_t>(i % 7));
      c.trigger_time_ns(t);
      left.push_back(rec::to_estimator_blobs(c.left().blobs()));
      right.push_back(rec::to_estimator_blobs(c.right().blobs()));
      const auto e = estimator->estimate(left.back(), right.back());
      rsms::BladeState s;
      s.seq_no(c.seq_no());
      s.status(static_cast<rsms::sample_status::SampleStatus>(static_cast<int>(e.status)));
      s.lag_deg(e.angles.lag_deg);
      s.flap_deg(e.angles.flap_deg);
      s.pitch_deg(e.angles.pitch_deg);
      // One statement per step: the order in which function arguments are evaluated is unspecified.
      t += 14'000'000;
      writer.append({t, c}, t);
      t += 14'000'000;
      writer.append({t, s}, t);
    }
    writer.close();
  }
  ~Fixture() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Fixture& fixture() {
  static Fixture f;
  return f;
}

// Rows read back as samples: SELECT in rec_seq order and CDR decode (what replay and reprocess do).
void BM_ReadRows_RecordingReader(benchmark::State& state) {
  rec::RecordingReader reader(fixture().path);
  std::int64_t rows = 0;
  for (auto _ : state) {
    reader.for_each(rec::Topic::kStereoCentroids, [&](rec::Arrival&& a) {
      benchmark::DoNotOptimize(a);
      ++rows;
      return true;
    });
  }
  state.SetItemsProcessed(rows);
}
BENCHMARK(BM_ReadRows_RecordingReader)->Unit(benchmark::kMillisecond)->UseRealTime();

// Peer: the bare SQLite C API stepping through the same rows' CDR bytes, nothing decoded.
void BM_ReadRows_BareSqliteSelect(benchmark::State& state) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(fixture().path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db, "SELECT rec_seq, recv_time_ns, cdr FROM stereo_centroids ORDER BY rec_seq", -1, &q, nullptr);
  std::int64_t rows = 0;
  for (auto _ : state) {
    std::size_t bytes = 0;
    while (sqlite3_step(q) == SQLITE_ROW) {
      bytes += static_cast<std::size_t>(sqlite3_column_bytes(q, 2));
      benchmark::DoNotOptimize(sqlite3_column_blob(q, 2));
      ++rows;
    }
    sqlite3_reset(q);
    benchmark::DoNotOptimize(bytes);
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  state.SetItemsProcessed(rows);
}
BENCHMARK(BM_ReadRows_BareSqliteSelect)->Unit(benchmark::kMillisecond)->UseRealTime();

// Reprocessing as `rsms replay --reprocess` does it: read, decode, estimate, compare with the recorded angles.
// Argument: estimating threads (0: one per hardware thread, what the command uses; 1: the sequential peer).
void BM_Reprocess_Recording(benchmark::State& state) {
  rec::RecordingReader reader(fixture().path);
  const auto workers = static_cast<unsigned>(state.range(0));
  std::int64_t samples = 0;
  const double cpu_start = process_cpu_seconds();
  for (auto _ : state) {
    const auto result = rec::reprocess_recording(reader, false, workers);
    if (result.differing != 0 || result.identical != kSamples) state.SkipWithError("reprocessing differs");
    samples += static_cast<std::int64_t>(result.samples);
  }
  state.SetItemsProcessed(samples);
  // Kept out of the benchmark's name (MeasureProcessCPUTime would add "/process_time": bench/summarize.py
  // finds the stage by its name).
  state.counters["process_cpu_ms"] =
      benchmark::Counter((process_cpu_seconds() - cpu_start) * 1e3, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Reprocess_Recording)->ArgName("workers")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Peer: the bare estimator on the same samples already in memory (the floor for reprocessing).
void BM_Reprocess_BareEstimatorInMemory(benchmark::State& state) {
  auto& f = fixture();
  std::int64_t samples = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < f.left.size(); ++i)
      benchmark::DoNotOptimize(f.estimator->estimate(f.left[i], f.right[i]));
    samples += static_cast<std::int64_t>(f.left.size());
  }
  state.SetItemsProcessed(samples);
}
BENCHMARK(BM_Reprocess_BareEstimatorInMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
