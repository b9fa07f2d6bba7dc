// rsms acquisition --simulate: the simulated cameras on pseudo-terminals plus the acquisition alone (issue 5).
// Every StereoCentroids is audited against what the cameras sent; the run ends with the accounting checks.
// With --publish it is the acquisition process of a split deployment: the records on DDS, and the health of its
// cameras and trigger judged from the acquisition's own counters (HealthStatus as "acquisition-self", issue 7).
#include <stdlib.h>

#include <atomic>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "components/acquisition/acquisition_component.hpp"
#include "health/health_component.hpp"
#include "health/health_config.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "simulation/rendered_blob_source.hpp"
#include "tools/json/json.hpp"
#include "tools/recording/recorded_blob_source.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/rsms/realtime_option.hpp"
#include "tools/run/health_thread.hpp"
#include "tools/run/process_memory.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace po = boost::program_options;

namespace rsms::cli {
namespace {

using namespace std::chrono_literals;

using Memory = tools::ProcessMemory;
Memory read_memory() { return tools::read_process_memory(); }

struct Options {
  double duration_s = 60.0;
  double rpm = 293.0;
  double byte_error_rate = 0.0;
  double drop_rate = 0.0;
  std::uint64_t seed = 1;
  double processing_delay_ms = 20.0;
  double noise_px = 0.05;
  int blade = 0;                      // the blade this stereo system looks at, 0..4
  std::string cameras = "projected";  // what the cameras see: projected centroids or rendered images
  std::string from_recording;         // feed the cameras with this recording's blobs instead of projected ones
  bool publish = false;               // also publish every StereoCentroids on DDS
  int wait_for_readers = 0;           // with publish: start triggering once this many readers have matched
  dds::ParticipantOptions dds;        // domain, partition, security (with publish)
  int stall_camera = -1;              // 0 left, 1 right: stalled (frames made, not written) for a while
  double stall_at_s = 2.0;            // after the first trigger
  double stall_for_s = 1.0;           // 0: until the end
  bool quiet = false;                 // no progress lines
};

// With --publish: how long discovery may settle before the first trigger, so that subscribers already on the bus
// (estimation, health) have matched this new participant and miss no VOLATILE sample (as `rsms run` does).
constexpr auto kDiscoverySettle = std::chrono::milliseconds(1500);
// --wait-for-readers: how often the match count is looked at, and for how long at most.
constexpr auto kReaderPoll = std::chrono::milliseconds(50);
constexpr int kReaderPollLimit = 600;  // 30 s

// A memory growth allowance for the flat-memory check (heap noise of the allocator and Asio's handler
// recycling); a per-trigger leak of even 100 bytes exceeds it within a 10-minute run.
constexpr long kMemoryGrowthAllowanceKb = 2048;

const char* yes(bool b) { return b ? "yes" : "NO"; }

class SimulatedAcquisitionRun {
 public:
  explicit SimulatedAcquisitionRun(const Options& o)
      : options_(o),
        participant_(o.publish ? std::make_unique<dds::DdsParticipant>(o.dds) : nullptr),
        writer_(o.publish ? std::make_unique<dds::TypedWriter<StereoCentroidsPubSubType>>(*participant_,
                                                                                          dds::kStereoCentroidsTopic)
                          : nullptr),
        rig_(
            runtime_.context(), rig_options(o), [this](const StereoCentroids& s) { publish(s); },
            [](int, platform::LinkState, const std::string& detail) { std::printf("link: %s\n", detail.c_str()); }) {
    if (o.publish) start_health();
  }

  int run(const std::string& summary_json) {
    runtime_.on_termination_signal([this](int) { finish(); });
    if (options_.publish) {
      std::printf("rsms acquisition: publishing StereoCentroids on DDS domain %d%s%s; discovery settles for %.1f s\n",
                  options_.dds.domain_id, options_.dds.partition.empty() ? "" : ", partition ",
                  (options_.dds.partition + security_note(options_.dds)).c_str(),
                  std::chrono::duration<double>(kDiscoverySettle).count());
      std::fflush(stdout);
      if (options_.wait_for_readers > 0) {
        wait_for_readers(0);
      } else {
        settle_.expires_after(kDiscoverySettle);
        settle_.async_wait([this](const boost::system::error_code& ec) {
          if (!ec && !finishing_) begin();
        });
      }
    } else {
      begin();
    }
    runtime_.run();
    if (health_thread_) health_thread_->stop();  // no health handler runs after this
    progress_.cancel();
    end_.cancel();
    if (readers_missing_) return kExitFailure;
    memory_end_ = read_memory();
    return report(summary_json);
  }

 private:
  // The health of the cameras and the trigger from the acquisition's own counters, wired as `rsms run` wires it
  // (tools/run/health_thread.hpp: a thread of its own, the acquisition's strand pinged, its counters read every
  // tick), publishing only those units, as "acquisition-self": across processes the fast signal of a stall.
  void start_health() {
    health_thread_ = std::make_unique<tools::HealthThread>();
    health::HealthComponentOptions options = health::HealthConfig().component_options();
    options.publication = health::Publication::kAcquisitionUnits;
    health_ = std::make_unique<health::HealthComponent>(health_thread_->make_strand(), *participant_, options,
                                                        [this](const HealthStatus&) { ++health_published_; });
    health_->set_event_log([](const std::string& line) {  // on the health thread
      std::printf("health: %s\n", line.c_str());
      std::fflush(stdout);
    });
    tools::watch_chain(*health_, rig_, nullptr);
  }

  // --stall-camera: the camera's frames are made but not written from --stall-at for --stall-for.
  void schedule_stall() {
    if (options_.stall_camera >= 0) switch_stall(true, options_.stall_at_s);
  }
  void switch_stall(bool stalled, double after_s) {
    stall_.expires_after(std::chrono::milliseconds(static_cast<std::int64_t>(after_s * 1000.0)));
    stall_.async_wait([this, stalled](const boost::system::error_code& ec) {
      if (ec || finishing_) return;
      rig_.camera(options_.stall_camera).stall(stalled);
      std::printf("rsms acquisition: camera %s %s at t = %.3f s\n", options_.stall_camera == 0 ? "left" : "right",
                  stalled ? "stalled" : "resumed", seconds_since_start());
      std::fflush(stdout);
      if (stalled && options_.stall_for_s > 0.0) switch_stall(false, options_.stall_for_s);
    });
  }

  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  // Every record, MISSING ones included, on the acquisition's strand.
  void publish(const StereoCentroids& s) {
    if (!writer_) return;
    health_->post(s);  // the window assessment and the per-camera rate monitors, as in `rsms run`
    if (writer_->write(s)) {
      ++published_;
      if (!s.complete()) ++published_missing_;
    } else {
      ++publish_failures_;
    }
  }

  void begin() {
    started_flag_ = true;
    rig_.start();
    if (health_) health_->start();
    memory_start_ = read_memory();
    started_ = std::chrono::steady_clock::now();
    schedule_stall();
    std::printf(
        "rsms acquisition: simulated cameras on %s and %s, %.1f rpm, %.0f s, byte error rate %g, drop rate %g\n",
        rig_.device_paths()[0].c_str(), rig_.device_paths()[1].c_str(), options_.rpm, options_.duration_s,
        options_.byte_error_rate, options_.drop_rate);
    std::fflush(stdout);
    schedule_progress(progress_, 1);
    end_.expires_after(std::chrono::milliseconds(static_cast<std::int64_t>(options_.duration_s * 1000.0)));
    end_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) finish();
    });
  }

  void schedule_progress(boost::asio::steady_timer& timer, int n) {
    timer.expires_at(started_ + std::chrono::seconds(10 * n));
    timer.async_wait([this, &timer, n](const boost::system::error_code& ec) {
      if (ec || finishing_) return;
      if (n == 1) memory_warm_ = read_memory();
      if (!options_.quiet)
        rig_.acquisition().read_counters([this, n](const acquisition::AcquisitionCounters& c) {
          const auto& a = rig_.audit().counters();
          const Memory m = read_memory();
          std::printf(
              "t = %4d s: triggers %llu paired %llu missing %llu | left accepted %llu lost %llu | right accepted %llu "
              "lost %llu | corrupted accepted %llu | rss %ld kB\n",
              10 * n, static_cast<unsigned long long>(c.triggers), static_cast<unsigned long long>(c.paired),
              static_cast<unsigned long long>(c.missing), static_cast<unsigned long long>(a.camera[0].accepted),
              static_cast<unsigned long long>(a.camera[0].lost), static_cast<unsigned long long>(a.camera[1].accepted),
              static_cast<unsigned long long>(a.camera[1].lost),
              static_cast<unsigned long long>(a.camera[0].corrupted_accepted + a.camera[1].corrupted_accepted),
              m.rss_kb);
          std::fflush(stdout);
        });
      schedule_progress(timer, n + 1);
    });
  }

  // --wait-for-readers N: the first trigger once N readers (estimation, health, ...) have matched the
  // StereoCentroids writer, however long discovery takes (a discovery server, a slow network), at most 30 s.
  void wait_for_readers(int polls) {
    const int matched = writer_->matched_readers();
    if (matched >= options_.wait_for_readers) {
      std::printf("rsms acquisition: %d StereoCentroids reader(s) matched after %.2f s\n", matched,
                  std::chrono::duration<double>(kReaderPoll * polls).count());
      std::fflush(stdout);
      begin();
      return;
    }
    if (polls >= kReaderPollLimit) {
      std::fprintf(stderr, "rsms acquisition: only %d of %d StereoCentroids readers matched within %.0f s\n", matched,
                   options_.wait_for_readers, std::chrono::duration<double>(kReaderPoll * polls).count());
      readers_missing_ = true;
      finish();
      return;
    }
    settle_.expires_after(kReaderPoll);
    settle_.async_wait([this, polls](const boost::system::error_code& ec) {
      if (!ec && !finishing_) wait_for_readers(polls + 1);
    });
  }

  // End of the run: the rig drains what was triggered and stops (every trigger ends as one record).
  void finish() {
    if (finishing_) return;
    finishing_ = true;
    settle_.cancel();
    stall_.cancel();
    if (health_) health_->stop();
    if (!started_flag_) {  // stopped while discovery settled: no trigger was issued, nothing to account for
      runtime_.stop();
      return;
    }
    elapsed_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    rig_.finish([this] { runtime_.stop(); });
  }

  static tools::SimulatedAcquisitionOptions rig_options(const Options& o) {
    tools::SimulatedAcquisitionOptions r;
    r.rpm = o.rpm;
    r.noise_px = o.noise_px;
    r.byte_error_rate = o.byte_error_rate;
    r.drop_rate = o.drop_rate;
    r.seed = o.seed;
    r.processing_delay_ms = o.processing_delay_ms;
    r.blade_id = static_cast<std::uint16_t>(o.blade);
    if (o.cameras == "images") {
      std::printf("rendering the target at the 7 nominal azimuths (4 noise draws each) for the cameras ...\n");
      std::fflush(stdout);
      simulation::RenderedBlobSourceOptions ro;
      ro.render.seed = o.seed;
      auto rendered = std::make_shared<simulation::RenderedBlobSource>(simulation::default_virtual_installation(), ro);
      std::printf("cameras see %d rendered images through the smart-camera firmware model\n", rendered->images());
      r.blob_source = [rendered](const acquisition::Trigger& t, std::uint8_t id, acquisition::CameraFrame& f) {
        (*rendered)(t, id, f);
      };
    }
    if (!o.from_recording.empty()) {
      auto recorded = std::make_shared<recording::RecordedBlobSource>(o.from_recording, r.blade_id);
      std::printf("cameras fed from %s: %zu recorded triggers, cyclically\n", o.from_recording.c_str(),
                  recorded->size());
      r.blob_source = [recorded](const acquisition::Trigger& t, std::uint8_t id, acquisition::CameraFrame& f) {
        (*recorded)(t, id, f);
      };
    }
    return r;
  }

  int report(const std::string& summary_json) {
    const auto& c = rig_.final_counters();
    const auto& a = rig_.audit().counters();
    bool records_ok = c.samples == c.triggers && c.paired + c.missing == c.triggers && a.samples == c.triggers &&
                      a.next_seq == c.triggers && a.duplicate_seq == 0 && rig_.audit().gaps() == 0;
    std::array<bool, 2> camera_ok{};
    bool corruption_ok = true;
    for (int cam = 0; cam < 2; ++cam) {
      const auto& ac = c.camera[cam].assembler;
      const auto& au = a.camera[cam];
      camera_ok[cam] = ac.accepted + ac.never_arrived == c.triggers && au.accepted == ac.accepted &&
                       au.lost == ac.never_arrived && au.lost_rejected + au.lost_never_arrived == au.lost;
      corruption_ok = corruption_ok && au.corrupted_accepted == 0 && au.unverifiable == 0;
    }
    const bool memory_evaluated = options_.duration_s >= 60.0 && memory_warm_.peak_kb > 0;
    const long growth_kb = memory_warm_.peak_kb > 0 ? memory_end_.peak_kb - memory_warm_.peak_kb : 0;
    const bool memory_ok = !memory_evaluated || growth_kb <= kMemoryGrowthAllowanceKb;
    const bool published_ok = !options_.publish || (published_ == c.samples && publish_failures_ == 0);
    const bool passed = records_ok && camera_ok[0] && camera_ok[1] && corruption_ok && memory_ok && published_ok;

    std::printf("summary after %.1f s:\n", elapsed_s_);
    std::printf(
        "  triggers %llu, paired samples %llu, MISSING records %llu (1/rev pulses %llu, late %llu, outliers %llu, "
        "extrapolated triggers %llu)\n",
        static_cast<unsigned long long>(c.triggers), static_cast<unsigned long long>(c.paired),
        static_cast<unsigned long long>(c.missing), static_cast<unsigned long long>(c.trigger_generator.pulses),
        static_cast<unsigned long long>(c.trigger_generator.pulses_late),
        static_cast<unsigned long long>(c.trigger_generator.pulses_outlier),
        static_cast<unsigned long long>(c.trigger_generator.triggers_extrapolated));
    for (int cam = 0; cam < 2; ++cam) {
      const auto& ac = c.camera[cam].assembler;
      const auto& d = c.camera[cam].decoder;
      const auto& au = a.camera[cam];
      const auto sent = rig_.camera(cam).log().counters();
      std::printf(
          "  %-5s: accepted %llu, lost %llu = rejected %llu + never arrived %llu | link rejections: crc %llu, length "
          "%llu, count %llu, truncated %llu, garbage bytes %llu, wrong camera %llu | late %llu, duplicate %llu, "
          "mismatched %llu | camera sent %llu (corrupted %llu), dropped %llu | corrupted accepted %llu\n",
          cam == 0 ? "left" : "right", static_cast<unsigned long long>(ac.accepted),
          static_cast<unsigned long long>(ac.never_arrived), static_cast<unsigned long long>(au.lost_rejected),
          static_cast<unsigned long long>(au.lost_never_arrived), static_cast<unsigned long long>(d.bad_crc),
          static_cast<unsigned long long>(d.bad_length), static_cast<unsigned long long>(d.bad_count),
          static_cast<unsigned long long>(d.truncated), static_cast<unsigned long long>(d.garbage_bytes),
          static_cast<unsigned long long>(c.camera[cam].wrong_camera_id), static_cast<unsigned long long>(ac.late),
          static_cast<unsigned long long>(ac.duplicate), static_cast<unsigned long long>(ac.mismatched),
          static_cast<unsigned long long>(sent.sent), static_cast<unsigned long long>(sent.corrupted),
          static_cast<unsigned long long>(sent.dropped), static_cast<unsigned long long>(au.corrupted_accepted));
    }
    std::printf(
        "  memory: rss %ld kB at start, %ld kB after 10 s, %ld kB at end; peak %ld kB at start, %ld kB after 10 s, %ld "
        "kB at end\n",
        memory_start_.rss_kb, memory_warm_.rss_kb, memory_end_.rss_kb, memory_start_.peak_kb, memory_warm_.peak_kb,
        memory_end_.peak_kb);
    if (options_.publish) {
      std::printf(
          "  published on DDS: %llu StereoCentroids (%llu MISSING records), %llu refused by DDS; %llu HealthStatus "
          "(acquisition-self camera-L, camera-R, trigger)\n",
          static_cast<unsigned long long>(published_), static_cast<unsigned long long>(published_missing_),
          static_cast<unsigned long long>(publish_failures_), static_cast<unsigned long long>(health_published_));
    }
    std::printf(
        "  checks: paired + missing = triggers: %s; left accepted + lost = triggers: %s; right: %s; "
        "no corrupted frame accepted: %s; memory flat: %s%s%s\n",
        yes(records_ok), yes(camera_ok[0]), yes(camera_ok[1]), yes(corruption_ok),
        memory_evaluated ? yes(memory_ok) : "not evaluated (< 60 s)",
        options_.publish ? "; every record published: " : "", options_.publish ? yes(published_ok) : "");
    std::printf("%s\n", passed ? "PASSED" : "FAILED");

    if (!summary_json.empty()) {
      std::ofstream out(summary_json);
      if (!out) {
        std::cerr << "rsms acquisition: cannot write '" << summary_json << "'\n";
        return kExitFailure;
      }
      out << json_summary(records_ok, camera_ok, corruption_ok, memory_evaluated, memory_ok, growth_kb, published_ok,
                          passed);
    }
    return passed ? kExitOk : kExitFailure;
  }

  std::string json_summary(bool records_ok, const std::array<bool, 2>& camera_ok, bool corruption_ok,
                           bool memory_evaluated, bool memory_ok, long growth_kb, bool published_ok,
                           bool passed) const {
    const auto& c = rig_.final_counters();
    const auto& a = rig_.audit().counters();
    json::Json o{{"mode", "simulate"},
                 {"duration_s", elapsed_s_},
                 {"rpm", options_.rpm},
                 {"byte_error_rate", options_.byte_error_rate},
                 {"drop_rate", options_.drop_rate},
                 {"seed", options_.seed},
                 {"triggers", c.triggers},
                 {"paired", c.paired},
                 {"missing", c.missing},
                 {"samples", c.samples}};
    if (options_.publish) {
      o["published"] = published_;
      o["published_missing"] = published_missing_;
      o["publish_failures"] = publish_failures_;
      o["health_published"] = health_published_.load();
      o["domain"] = options_.dds.domain_id;
    }
    o["trigger_generator"] = json::Json{{"pulses", c.trigger_generator.pulses},
                                        {"pulses_late", c.trigger_generator.pulses_late},
                                        {"pulses_missing", c.trigger_generator.pulses_missing},
                                        {"pulses_spurious", c.trigger_generator.pulses_spurious},
                                        {"pulses_outlier", c.trigger_generator.pulses_outlier},
                                        {"relocks", c.trigger_generator.relocks},
                                        {"triggers_extrapolated", c.trigger_generator.triggers_extrapolated}};
    json::Json cameras;
    for (int cam = 0; cam < 2; ++cam) {
      const auto& ac = c.camera[cam].assembler;
      const auto& d = c.camera[cam].decoder;
      const auto& au = a.camera[cam];
      const auto sent = rig_.camera(cam).log().counters();
      cameras[cam == 0 ? "left" : "right"] =
          json::Json{{"accepted", ac.accepted},
                     {"lost", ac.never_arrived},
                     {"rejected", au.lost_rejected},
                     {"never_arrived", au.lost_never_arrived},
                     {"corrupted_accepted", au.corrupted_accepted},
                     {"unverifiable", au.unverifiable},
                     {"link_rejections", json::Json{{"bad_crc", d.bad_crc},
                                                    {"bad_length", d.bad_length},
                                                    {"bad_count", d.bad_count},
                                                    {"truncated", d.truncated},
                                                    {"garbage_bytes", d.garbage_bytes},
                                                    {"wrong_camera_id", c.camera[cam].wrong_camera_id}}},
                     {"assembler_discards", json::Json{{"late", ac.late},
                                                       {"duplicate", ac.duplicate},
                                                       {"mismatched", ac.mismatched},
                                                       {"unexpected", ac.unexpected}}},
                     {"camera_sent", json::Json{{"frames", sent.triggers},
                                                {"sent", sent.sent},
                                                {"corrupted", sent.corrupted},
                                                {"bits_flipped", sent.bits_flipped},
                                                {"dropped", sent.dropped},
                                                {"stalled", sent.stalled},
                                                {"overrun", sent.overrun},
                                                {"bytes_written", sent.bytes_written}}},
                     {"link", json::Json{{"bytes_in", d.bytes_in},
                                         {"opens", c.camera[cam].link_opens},
                                         {"losses", c.camera[cam].link_losses}}}};
    }
    o["cameras"] = std::move(cameras);
    o["memory_kb"] = json::Json{{"rss_start", memory_start_.rss_kb},      {"rss_after_10s", memory_warm_.rss_kb},
                                {"rss_end", memory_end_.rss_kb},          {"peak_start", memory_start_.peak_kb},
                                {"peak_after_10s", memory_warm_.peak_kb}, {"peak_end", memory_end_.peak_kb},
                                {"peak_growth_after_10s", growth_kb}};
    // null: not judged (a run too short for the memory check; no bus without --publish).
    o["checks"] =
        json::Json{{"records_equal_triggers", records_ok},
                   {"left_accounted", camera_ok[0]},
                   {"right_accounted", camera_ok[1]},
                   {"no_corrupted_frame_accepted", corruption_ok},
                   {"memory_flat", memory_evaluated ? json::Json(memory_ok) : json::Json(nullptr)},
                   {"every_record_published", options_.publish ? json::Json(published_ok) : json::Json(nullptr)}};
    o["passed"] = passed;
    return json::to_text(o, 1) + "\n";
  }

  Options options_;
  platform::Runtime runtime_{1};
  // Declared before the rig (whose sink writes to them) and after the runtime: destroyed in the right order.
  std::unique_ptr<dds::DdsParticipant> participant_;
  std::unique_ptr<dds::TypedWriter<StereoCentroidsPubSubType>> writer_;
  tools::SimulatedAcquisition rig_;
  boost::asio::steady_timer settle_{runtime_.context()};
  boost::asio::steady_timer progress_{runtime_.context()};
  boost::asio::steady_timer end_{runtime_.context()};
  boost::asio::steady_timer stall_{runtime_.context()};
  // With publish. The thread before the component: run() stops the thread, and the component, whose strand and
  // timers live on the thread's io_context, is destroyed before that context (ASan found the other order).
  std::unique_ptr<tools::HealthThread> health_thread_;
  std::unique_ptr<health::HealthComponent> health_;
  std::atomic<std::uint64_t> health_published_{0};  // counted on the health thread
  std::uint64_t published_ = 0;
  std::uint64_t published_missing_ = 0;
  std::uint64_t publish_failures_ = 0;
  bool started_flag_ = false;
  std::chrono::steady_clock::time_point started_;
  Memory memory_start_, memory_warm_, memory_end_;
  double elapsed_s_ = 0.0;
  bool finishing_ = false;
  bool readers_missing_ = false;  // --wait-for-readers gave up: the run fails
};

}  // namespace

int run_acquisition(const std::vector<std::string>& args) {
  po::options_description options("Options");
  Options o;
  options.add_options()("simulate", po::bool_switch(), "simulated cameras on pseudo-terminals (required for now)")(
      "duration", po::value<double>(&o.duration_s)->default_value(60.0)->value_name("S"), "run time, seconds")(
      "rpm", po::value<double>(&o.rpm)->default_value(293.0)->value_name("R"), "rotor speed, rpm (constant)")(
      "byte-error-rate", po::value<double>(&o.byte_error_rate)->default_value(0.0)->value_name("X"),
      "probability per byte of one flipped bit, [0, 1]")(
      "drop-rate", po::value<double>(&o.drop_rate)->default_value(0.0)->value_name("Y"),
      "probability per frame of not sending it")("seed",
                                                 po::value<std::uint64_t>(&o.seed)->default_value(1)->value_name("N"),
                                                 "seed of the centroid noise and the faults")(
      "processing-delay-ms", po::value<double>(&o.processing_delay_ms)->default_value(20.0)->value_name("MS"),
      "camera processing time from trigger to frame, ms")(
      "blade", po::value<int>(&o.blade)->default_value(0)->value_name("B"), "blade id of the samples, 0..4")(
      "cameras", po::value<std::string>(&o.cameras)->default_value("projected")->value_name("projected|images"),
      "what the cameras see: projected (centroids of the camera model at each trigger's true azimuth) or\n"
      "images (the target rendered at each k's nominal azimuth, through the smart-camera firmware model)")(
      "from-recording", po::value<std::string>(&o.from_recording)->value_name("FILE"),
      "the cameras send the blobs of this recording (rsms record) instead of projected ones")(
      "publish", po::bool_switch(&o.publish),
      "also publish every StereoCentroids (MISSING records included) on DDS, for `rsms estimation` and\n"
      "`rsms health` in other processes (the first trigger after 1.5 s of discovery), and the HealthStatus of\n"
      "camera-L, camera-R and trigger judged from the acquisition's own counters (component acquisition-self)")(
      "wait-for-readers", po::value<int>(&o.wait_for_readers)->default_value(0)->value_name("N"),
      "with --publish: the first trigger once N StereoCentroids readers have matched instead of after 1.5 s\n"
      "(at most 30 s, then exit 1): no record is lost to a discovery slower than the settle time")(
      "stall-camera", po::value<std::string>()->value_name("left|right"),
      "left or right: that camera stalls (frames made, not written) at --stall-at for --stall-for")(
      "stall-at", po::value<double>(&o.stall_at_s)->default_value(2.0)->value_name("S"),
      "with --stall-camera: seconds after the first trigger")(
      "stall-for", po::value<double>(&o.stall_for_s)->default_value(1.0)->value_name("S"),
      "with --stall-camera: how long, seconds (0: until the end)");
  add_json_option(options, "also write the summary to FILE");
  add_quiet_option(options, "no progress line every 10 s (the summary only)");
  add_dds_options(options, "acquisition");  // with --publish
  add_realtime_option(options);
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "acquisition",
      "Runs two simulated smart cameras writing real camera-link frames into pseudo-terminals, and the acquisition\n"
      "reading them like RS-422 devices (1/rev pulses from the virtual rotor, N = 7 triggers per revolution).\n"
      "The cameras see the target projected at the blade pose of the trigger's true azimuth, or, with\n"
      "--from-recording, send the blobs each camera sent for the recorded trigger of the same seq no.\n"
      "Prints a progress line every 10 s and a summary: triggers, paired samples, MISSING records, and per camera\n"
      "frames accepted, lost = rejected + never arrived (trigger level), and link rejections by reason. Checks:\n"
      "paired + missing = triggers; per camera accepted + lost = triggers; no corrupted frame accepted (every\n"
      "accepted frame is compared with what the camera sent); memory flat (runs of 60 s or more); with --publish,\n"
      "every record published (the summary gains \"published\"). Exit 1 if a check fails. SIGINT/SIGTERM end\n"
      "the run early: what was triggered is drained, then the summary.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  if (!vm["simulate"].as<bool>()) {
    return report_usage_error("acquisition", "--simulate is required (hardware links come with the 'run' command)");
  }
  if (!(o.duration_s > 0.0 && o.duration_s <= 86400.0)) {
    return report_usage_error("acquisition", "--duration must be in (0, 86400] s");
  }
  if (!(o.rpm >= 10.0 && o.rpm <= 100000.0)) return report_usage_error("acquisition", "--rpm must be in [10, 100000]");
  if (!(o.byte_error_rate >= 0.0 && o.byte_error_rate <= 1.0)) {
    return report_usage_error("acquisition", "--byte-error-rate must be in [0, 1]");
  }
  if (!(o.drop_rate >= 0.0 && o.drop_rate <= 1.0)) {
    return report_usage_error("acquisition", "--drop-rate must be in [0, 1]");
  }
  if (o.cameras != "projected" && o.cameras != "images") {
    return report_usage_error("acquisition", "--cameras must be projected or images, not '" + o.cameras + "'");
  }
  if (o.cameras == "images" && !o.from_recording.empty()) {
    return report_usage_error("acquisition", "--cameras images and --from-recording exclude each other");
  }
  if (o.blade < 0 || o.blade > 4) return report_usage_error("acquisition", "--blade must be in 0..4");
  if (vm.count("stall-camera") != 0) {
    const std::string side = vm["stall-camera"].as<std::string>();
    if (side != "left" && side != "right") {
      return report_usage_error("acquisition", "--stall-camera must be left or right, not '" + side + "'");
    }
    o.stall_camera = side == "left" ? 0 : 1;
  }
  if (!(o.stall_at_s >= 0.0 && o.stall_at_s <= 86400.0) || !(o.stall_for_s >= 0.0 && o.stall_for_s <= 86400.0)) {
    return report_usage_error("acquisition", "--stall-at and --stall-for must be in [0, 86400] s");
  }
  if (!o.publish && (!vm["domain"].defaulted() || !vm["partition"].defaulted() || vm.count("secure") != 0)) {
    return report_usage_error("acquisition", "--domain, --partition and --secure go with --publish");
  }
  if (o.wait_for_readers < 0 || o.wait_for_readers > 64) {
    return report_usage_error("acquisition", "--wait-for-readers must be in 0..64");
  }
  if (o.wait_for_readers > 0 && !o.publish)
    return report_usage_error("acquisition", "--wait-for-readers goes with --publish");
  apply_realtime_option(vm);  // before any participant or thread exists
  o.dds = dds_participant_options(vm, "rsms-acquisition");
  if (!(o.processing_delay_ms >= 0.0 && o.processing_delay_ms <= 1000.0)) {
    return report_usage_error("acquisition", "--processing-delay-ms must be in [0, 1000]");
  }
  o.quiet = given(vm, "quiet");
  const std::string summary = vm.count("json") != 0 ? vm["json"].as<std::string>() : std::string();
  try {
    SimulatedAcquisitionRun run(o);
    return run.run(summary);
  } catch (const std::exception& e) {
    std::cerr << "rsms acquisition: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace rsms::cli
