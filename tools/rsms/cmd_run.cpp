// rsms run: the main job, the embedded default on the virtual rig. The rotor at nominal rpm in trimmed flight,
// the 1/rev pulse, the trigger generator, two simulated smart cameras on pseudo-terminals, the acquisition,
// the estimation with harmonics, and health, all in one process (health on an io_context and thread of its
// own), publishing everything on DDS (loopback). One line per revolution; a summary at the end.
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "components/estimation/estimation_component.hpp"
#include "health/health_component.hpp"
#include "health/health_config.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "simulation/virtual_installation.hpp"
#include "tools/pai/pai_model.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/rsms/realtime_option.hpp"
#include "tools/run/health_thread.hpp"
#include "tools/run/process_memory.hpp"
#include "tools/run/run_config.hpp"
#include "tools/run/session_publisher.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

namespace {

using namespace std::chrono_literals;

// How long `rsms run` lets DDS discovery settle before the first trigger (participant announcements every 1 s).
constexpr auto kDiscoverySettle = std::chrono::milliseconds(1500);

}  // namespace

int run_run(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("duration", po::value<double>()->default_value(0.0), "stop after S seconds (0: until Ctrl-C)")(
      "config", po::value<std::string>(), "run configuration YAML (keys in tools/docs/run.md)")(
      "blade", po::value<int>(), "blade id 0..4 (overrides the configuration)")(
      "summary-json", po::value<std::string>(), "write the run summary to FILE")(
      "quiet", "no line per revolution (the summary only)");
  add_dds_options(options, "run");
  add_realtime_option(options);
  const auto parsed = parse_options(
      "run", "[--duration S] [--config FILE] [--domain N] [--secure DIR] [--blade N] [--summary-json FILE]",
      "The main job: the whole chain on the built-in virtual rig (rotor, trigger generator, simulated cameras on\n"
      "pseudo-terminals, acquisition, estimation, harmonics, health), publishing every topic on DDS (loopback).\n"
      "Prints one line per revolution and a summary. Watch it with `rsms pai`, record it with `rsms record`.",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const double duration_s = vm["duration"].as<double>();
  if (duration_s < 0) throw UsageError{"--duration must be >= 0"};
  tools::RunConfig config = tools::default_run_config();
  std::string config_text;
  if (vm.count("config") != 0) {
    const std::string path = vm["config"].as<std::string>();
    require_readable_file("--config", path);
    config = tools::load_run_config(path);  // a bad file stops here, naming file, key, value and bound
    config_text = tools::read_text_file(path);
  }
  if (vm.count("blade") != 0) {
    const int blade = vm["blade"].as<int>();
    if (blade < 0 || blade > 4) throw UsageError{"--blade must be 0..4 (got " + std::to_string(blade) + ")"};
    config.rig.blade_id = static_cast<std::uint16_t>(blade);
  }
  if (config_text.empty()) config_text = tools::to_yaml(config);
  const bool quiet = vm.count("quiet") != 0;

  apply_realtime_option(vm);  // before any participant or thread exists
  platform::Runtime runtime(1);
  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-run");
  dds::DdsParticipant participant(dds_options);

  // What this run is made of, for recorders and late joiners.
  const auto installation = simulation::default_virtual_installation();
  const auto target = simulation::target_for(installation, config.rig.pattern);
  const tools::SessionPublisher session(participant, "rsms-run", config, config_text, installation, target);

  // Estimation: its own strand; per revolution a line through the PAI's display model.
  pai::PaiModel display;
  auto print = [&](const pai::PaiModel::Lines& lines) {
    if (quiet) return;
    for (const auto& l : lines) std::cout << l << "\n";
    if (!lines.empty()) std::cout.flush();
  };
  // Health (health/health_component.hpp) with the health configuration's defaults, as `rsms health` without
  // --config: the window assessment, the watchdogs (pings of both strands, per-camera frame and trigger
  // watchdogs from the acquisition's counters) and the monitors, from what the components hand it. On a thread
  // of its own (tools/run/health_thread.hpp): a hung component must not hang the health loop. Its HealthStatus
  // lines are printed from the estimation's strand, where the display lives.
  tools::HealthThread health_thread;
  const platform::Strand estimation_strand = runtime.make_strand();
  health::HealthComponent health(
      health_thread.make_strand(), participant, health::HealthConfig().component_options(),
      [&](const HealthStatus& h) { boost::asio::post(estimation_strand, [&, h] { print(display.on_health(h)); }); });
  estimation::EstimationComponent estimation(
      estimation_strand, participant,
      estimation::EstimationStage(estimation::SampleEstimator(installation.stereo, target), 7),
      estimation::EstimationRole::kPrimary,
      {[&](const BladeState& s) {
         display.on_blade_state(s);
         health.post(s);
       },
       [&](const RotorHarmonics& h) { print(display.on_harmonics(h)); }});

  // Acquisition on the virtual rig: every StereoCentroids goes on the bus and straight to estimation.
  dds::TypedWriter<StereoCentroidsPubSubType> centroids_writer(participant, dds::kStereoCentroidsTopic);
  std::uint64_t centroids_published = 0;
  tools::SimulatedAcquisition rig(runtime.context(), config.rig, [&](const StereoCentroids& s) {
    if (centroids_writer.write(s)) ++centroids_published;
    estimation.post(s);
    health.post(s);
  });
  tools::watch_chain(health, rig, &estimation_strand);  // pings and frame watchdogs, before health.start()

  std::cout << "rsms run: virtual rig, pattern "
            << (config.rig.pattern == estimation::Pattern::A   ? "A"
                : config.rig.pattern == estimation::Pattern::B ? "B"
                                                               : "C")
            << ", " << config.rig.rpm << " rpm, blade " << config.rig.blade_id << ", cameras on "
            << rig.device_paths()[0] << " and " << rig.device_paths()[1] << ", DDS domain " << dds_options.domain_id
            << security_note(dds_options)
            << (duration_s > 0 ? ", " + std::to_string(static_cast<int>(duration_s)) + " s" : std::string("")) << "\n"
            << std::flush;

  // Subscribers already on the bus (a recorder, the PAI) need a moment to match this new participant; samples
  // written before a VOLATILE reader has matched are lost to it. The rig starts after discovery has settled.
  boost::asio::steady_timer settle(runtime.context());
  boost::asio::steady_timer end(runtime.context());
  bool started = false;
  bool finishing = false;
  auto finish = [&] {
    if (finishing) return;
    finishing = true;
    settle.cancel();
    health.stop();
    if (!started) {  // stopped while discovery settled: no trigger was issued, nothing to account for
      runtime.stop();
      return;
    }
    rig.finish([&] { estimation.finish([&] { runtime.stop(); }); });
  };
  // Memory: 10 s into the run (warmed up: pools, DDS histories and buffers at their working size) and at the end.
  boost::asio::steady_timer warm(runtime.context());
  tools::ProcessMemory memory_warm, memory_end;
  settle.expires_after(kDiscoverySettle);
  settle.async_wait([&](const boost::system::error_code& ec) {
    if (ec || finishing) return;
    started = true;
    rig.start();
    health.start();
    warm.expires_after(std::chrono::seconds(10));
    warm.async_wait([&](const boost::system::error_code& e) {
      if (!e) memory_warm = tools::read_process_memory();
    });
    if (duration_s > 0) {
      end.expires_after(std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000)));
      end.async_wait([&](const boost::system::error_code& e) {
        if (!e) finish();
      });
    }
  });
  runtime.on_termination_signal([&](int) { finish(); });
  runtime.run();
  health_thread.stop();
  warm.cancel();
  memory_end = tools::read_process_memory();
  const long growth_kb = memory_warm.rss_kb > 0 ? memory_end.rss_kb - memory_warm.rss_kb : 0;

  const auto& acq = rig.final_counters();
  const auto& est = estimation.counters();
  const auto& audit = rig.audit().counters();
  const std::uint64_t corrupted = audit.camera[0].corrupted_accepted + audit.camera[1].corrupted_accepted;
  // Accepted frames the audit could no longer find in the camera's log: not checked, so not known to be intact.
  const std::uint64_t unverifiable = audit.camera[0].unverifiable + audit.camera[1].unverifiable;
  const bool adds_up = est.triggers == est.valid + est.recovered + est.degraded + est.invalid + est.missing &&
                       est.triggers == acq.triggers && acq.paired + acq.missing == acq.triggers;
  std::cout << "rsms run: " << acq.triggers << " triggers, " << est.triggers << " samples (valid " << est.valid
            << ", recovered " << est.recovered << ", degraded " << est.degraded << ", invalid " << est.invalid
            << ", missing " << est.missing << "), " << est.harmonics_published << " revolutions, "
            << centroids_published << " centroid samples published, corrupted frames accepted " << corrupted
            << ", unverifiable frames " << unverifiable << ", counters add up: " << (adds_up ? "yes" : "NO") << "\n";
  std::cout << "rsms run: memory: RSS " << memory_warm.rss_kb << " kB after 10 s, " << memory_end.rss_kb
            << " kB at the end (growth " << growth_kb << " kB), peak " << memory_end.peak_kb << " kB"
            << (memory_warm.rss_kb > 0 ? "" : " (run shorter than 10 s: no growth measured)") << "\n";
  if (vm.count("summary-json") != 0) {
    const std::string path = vm["summary-json"].as<std::string>();
    std::ofstream out(path);
    out << "{\"triggers\": " << acq.triggers << ", \"samples\": {\"valid\": " << est.valid
        << ", \"recovered\": " << est.recovered << ", \"degraded\": " << est.degraded
        << ", \"invalid\": " << est.invalid << ", \"missing\": " << est.missing
        << "}, \"samples_published\": " << est.triggers << ", \"revolutions\": " << est.harmonics_published
        << ", \"centroids_published\": " << centroids_published << ", \"corrupted_frames_accepted\": " << corrupted
        << ", \"unverifiable_frames\": " << unverifiable << ", \"counters_add_up\": " << (adds_up ? "true" : "false")
        << ", \"memory_kb\": {\"rss_after_10s\": " << memory_warm.rss_kb << ", \"rss_end\": " << memory_end.rss_kb
        << ", \"rss_growth_after_10s\": " << growth_kb << ", \"peak\": " << memory_end.peak_kb << "}}\n";
    if (!out) {
      std::cerr << "rsms run: cannot write " << path << "\n";
      return kExitFailure;
    }
  }
  return adds_up && corrupted == 0 && unverifiable == 0 && acq.triggers > 0 ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
