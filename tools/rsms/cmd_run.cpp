// rsms run: the main job, the embedded default on the virtual rig. The rotor at nominal rpm in trimmed flight,
// the 1/rev pulse, the trigger generator, two simulated smart cameras on pseudo-terminals, the acquisition,
// the estimation with harmonics, the rotor state (RotorState at every trigger) and health, all in one process (health
// on an io_context and thread of its own), publishing everything on DDS (loopback). One line per revolution; a summary
// at the end. The command is parse (RunOptions) -> run (RunResult) -> report.
#include <boost/asio/post.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "components/estimation/estimation_component.hpp"
#include "components/rotor_state/rotor_state_component.hpp"
#include "components/rotor_state/rotor_state_config.hpp"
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
#include "tools/rsms/run_session.hpp"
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
// The rig's rotor has the AW139's five blades; with one of them measured, RotorState is the single-blade estimate of
// a five-blade rotor (identical blades assumed, components/rotor_state/docs/README.md).
constexpr int kRotorBlades = 5;

struct RunOptions {
  double duration_s = 0.0;  // 0: until a signal
  tools::RunConfig config;
  rotor_state::RotorStateConfig rotor_state;  // the filter's table (components/rotor_state/docs/README.md)
  std::string config_text;                    // the file as given, or the defaults as YAML: what the session publishes
  std::string json_path;                      // empty: no JSON summary
  bool quiet = false;
  dds::ParticipantOptions dds;
};

// What the run counted, from each part of the chain.
struct RunResult {
  acquisition::AcquisitionCounters acquisition;
  estimation::SampleCounters estimation;
  std::uint64_t centroids_published = 0;
  // RotorStates written, and per status (rsms::sample_status order: VALID, RECOVERED, DEGRADED, INVALID, MISSING).
  std::uint64_t rotor_states = 0;
  std::array<std::uint64_t, 5> rotor_status{};
  std::uint64_t gated = 0;  // samples the filter's chi-square gate rejected
  std::uint64_t corrupted_accepted = 0;
  std::uint64_t unverifiable = 0;  // accepted frames the audit could no longer find in the camera's log
  tools::ProcessMemory memory_after_10s, memory_end;
};

std::optional<RunOptions> parse(const std::vector<std::string>& args, int& exit_now) {
  po::options_description options("Options");
  options.add_options()("duration", po::value<double>()->default_value(0.0)->value_name("S"),
                        "stop after S seconds (0: until Ctrl-C)")(
      "config", po::value<std::string>()->value_name("FILE"), "run configuration YAML (keys in tools/docs/run.md)")(
      "blade", po::value<int>()->value_name("N"), "blade id 0..4 (overrides the configuration)")(
      "rotor-state-config", po::value<std::string>()->value_name("FILE"),
      "the rotor-state filter's keys (components/rotor_state/docs/README.md)");
  add_json_option(options, "write the run summary to FILE");
  add_quiet_option(options, "no line per revolution (the summary only)");
  add_dds_options(options, "run");
  add_realtime_option(options);
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "run",
      "The main job: the whole chain on the built-in virtual rig (rotor, trigger generator, simulated cameras on\n"
      "pseudo-terminals, acquisition, estimation, harmonics, health), publishing every topic on DDS (loopback).\n"
      "Prints one line per revolution and a summary. Watch it with `rsms pai`, record it with `rsms record`.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) {
    exit_now = *parsed.exit_now;
    return std::nullopt;
  }
  const auto& vm = parsed.values;
  RunOptions o;
  o.duration_s = vm["duration"].as<double>();
  if (o.duration_s < 0) throw UsageError{"--duration must be >= 0"};
  o.config = tools::default_run_config();
  if (vm.count("config") != 0) {
    const std::string path = vm["config"].as<std::string>();
    require_readable_file("--config", path);
    o.config = tools::load_run_config(path);  // a bad file stops here, naming file, key, value and bound
    o.config_text = tools::read_text_file(path);
  }
  if (vm.count("blade") != 0) {
    const int blade = vm["blade"].as<int>();
    if (blade < 0 || blade > 4) throw UsageError{"--blade must be 0..4 (got " + std::to_string(blade) + ")"};
    o.config.rig.blade_id = static_cast<std::uint16_t>(blade);
  }
  if (vm.count("rotor-state-config") != 0) {
    const std::string path = vm["rotor-state-config"].as<std::string>();
    require_readable_file("--rotor-state-config", path);
    o.rotor_state = rotor_state::load_rotor_state_config(path);  // refused naming file, key, value and bound
  }
  if (o.config_text.empty()) o.config_text = tools::to_yaml(o.config);
  if (vm.count("json") != 0) o.json_path = vm["json"].as<std::string>();
  o.quiet = given(vm, "quiet");
  apply_realtime_option(vm);  // the process's scheduling, before run() makes any participant or thread
  o.dds = dds_participant_options(vm, "rsms-run");
  return o;
}

RunResult run(const RunOptions& o) {
  const tools::RunConfig& config = o.config;
  platform::Runtime runtime(1);
  dds::DdsParticipant participant(o.dds);

  // What this run is made of, for recorders and late joiners.
  const auto installation = simulation::default_virtual_installation();
  const auto target = simulation::target_for(installation, config.rig.pattern);
  const tools::SessionPublisher session(participant, "rsms-run", config, o.config_text, installation, target);

  // Estimation: its own strand; per revolution a line through the PAI's display model.
  pai::PaiModel display;
  auto print = [&](const pai::PaiModel::Lines& lines) {
    if (o.quiet) return;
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
  // The rotor state on a strand of its own: every BladeState of the measured blade gives one RotorState.
  RunResult result;
  rotor_state::RotorStateComponent rotor(
      runtime.make_strand(), participant,
      rotor_state::RotorStateStage(o.rotor_state.filter_parameters(),
                                   o.rotor_state.stage_options(kRotorBlades, config.rig.blade_id)),
      [&](const RotorState& s) {
        ++result.rotor_states;
        const auto status = static_cast<std::size_t>(s.status());
        if (status < result.rotor_status.size()) ++result.rotor_status[status];
        result.gated = s.gated_samples();
      });
  estimation::EstimationComponent estimation(
      estimation_strand, participant,
      estimation::EstimationStage(estimation::SampleEstimator(installation.stereo, target), 7),
      estimation::EstimationRole::kPrimary,
      {[&](const BladeState& s) {
         display.on_blade_state(s);
         health.post(s);
         rotor.post(s);
       },
       [&](const RotorHarmonics& h) { print(display.on_harmonics(h)); }});

  // Acquisition on the virtual rig: every StereoCentroids goes on the bus and straight to estimation.
  dds::TypedWriter<StereoCentroidsPubSubType> centroids_writer(participant, dds::kStereoCentroidsTopic);
  tools::SimulatedAcquisition rig(runtime.context(), config.rig, [&](const StereoCentroids& s) {
    if (centroids_writer.write(s)) ++result.centroids_published;
    estimation.post(s);
    health.post(s);
  });
  tools::watch_chain(health, rig, &estimation_strand);  // pings and frame watchdogs, before health.start()

  std::cout << "rsms run: virtual rig, pattern "
            << (config.rig.pattern == estimation::Pattern::A   ? "A"
                : config.rig.pattern == estimation::Pattern::B ? "B"
                                                               : "C")
            << ", " << config.rig.rpm << " rpm, blade " << config.rig.blade_id << ", cameras on "
            << rig.device_paths()[0] << " and " << rig.device_paths()[1] << ", DDS domain " << o.dds.domain_id
            << security_note(o.dds)
            << (o.duration_s > 0 ? ", " + std::to_string(static_cast<int>(o.duration_s)) + " s" : std::string(""))
            << "\n"
            << std::flush;

  RunSession run_session(runtime, kDiscoverySettle, o.duration_s,
                         {[&] {
                            rig.start();
                            health.start();
                          },
                          [&](bool started) {
                            health.stop();
                            if (!started) {  // stopped while discovery settled: no trigger, nothing to account for
                              runtime.stop();
                              return;
                            }
                            // The rotor state last: the estimation posted every BladeState to it before its own
                            // finish, so the rotor state's finish comes after the last RotorState.
                            rig.finish([&] { estimation.finish([&] { rotor.finish([&] { runtime.stop(); }); }); });
                          }});
  run_session.run();
  health_thread.stop();
  result.memory_after_10s = run_session.memory_after_10s();
  result.memory_end = tools::read_process_memory();

  result.acquisition = rig.final_counters();
  result.estimation = estimation.counters();
  const auto& audit = rig.audit().counters();
  result.corrupted_accepted = audit.camera[0].corrupted_accepted + audit.camera[1].corrupted_accepted;
  result.unverifiable = audit.camera[0].unverifiable + audit.camera[1].unverifiable;
  return result;
}

// The summary lines and the JSON; exit 0 only when the counters add up and every accepted frame was intact.
int report(const RunOptions& o, const RunResult& r) {
  const auto& acq = r.acquisition;
  const auto& est = r.estimation;
  std::uint64_t rotor_counted = 0;
  for (const auto n : r.rotor_status) rotor_counted += n;
  // One RotorState per trigger, each with one status.
  const bool adds_up = est.triggers == est.valid + est.recovered + est.degraded + est.invalid + est.missing &&
                       est.triggers == acq.triggers && acq.paired + acq.missing == acq.triggers &&
                       r.rotor_states == est.triggers && rotor_counted == r.rotor_states;
  const long growth_kb = rss_growth_kb(r.memory_after_10s, r.memory_end);
  std::cout << "rsms run: " << acq.triggers << " triggers, " << est.triggers << " samples (valid " << est.valid
            << ", recovered " << est.recovered << ", degraded " << est.degraded << ", invalid " << est.invalid
            << ", missing " << est.missing << "), " << est.harmonics_published << " revolutions, "
            << r.centroids_published << " centroid samples published, " << r.rotor_states << " rotor states (valid "
            << r.rotor_status[0] << ", recovered " << r.rotor_status[1] << ", degraded " << r.rotor_status[2]
            << ", invalid " << r.rotor_status[3] << ", missing " << r.rotor_status[4] << ", gated samples " << r.gated
            << "), corrupted frames accepted " << r.corrupted_accepted << ", unverifiable frames " << r.unverifiable
            << ", counters add up: " << (adds_up ? "yes" : "NO") << "\n";
  std::cout << "rsms run: memory: RSS " << r.memory_after_10s.rss_kb << " kB after 10 s, " << r.memory_end.rss_kb
            << " kB at the end (growth " << growth_kb << " kB), peak " << r.memory_end.peak_kb << " kB"
            << (r.memory_after_10s.rss_kb > 0 ? "" : " (run shorter than 10 s: no growth measured)") << "\n";
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << "{\"triggers\": " << acq.triggers << ", \"samples\": {\"valid\": " << est.valid
        << ", \"recovered\": " << est.recovered << ", \"degraded\": " << est.degraded
        << ", \"invalid\": " << est.invalid << ", \"missing\": " << est.missing
        << "}, \"samples_published\": " << est.triggers << ", \"revolutions\": " << est.harmonics_published
        << ", \"centroids_published\": " << r.centroids_published
        << ", \"rotor_states\": {\"written\": " << r.rotor_states << ", \"valid\": " << r.rotor_status[0]
        << ", \"recovered\": " << r.rotor_status[1] << ", \"degraded\": " << r.rotor_status[2]
        << ", \"invalid\": " << r.rotor_status[3] << ", \"missing\": " << r.rotor_status[4]
        << ", \"gated_samples\": " << r.gated << "}"
        << ", \"corrupted_frames_accepted\": " << r.corrupted_accepted
        << ", \"unverifiable_frames\": " << r.unverifiable << ", \"counters_add_up\": " << (adds_up ? "true" : "false")
        << ", \"memory_kb\": {\"rss_after_10s\": " << r.memory_after_10s.rss_kb
        << ", \"rss_end\": " << r.memory_end.rss_kb << ", \"rss_growth_after_10s\": " << growth_kb
        << ", \"peak\": " << r.memory_end.peak_kb << "}}\n";
    if (!out) {
      std::cerr << "rsms run: cannot write " << o.json_path << "\n";
      return kExitFailure;
    }
  }
  return adds_up && r.corrupted_accepted == 0 && r.unverifiable == 0 && acq.triggers > 0 ? kExitOk : kExitFailure;
}

}  // namespace

int run_run(const std::vector<std::string>& args) {
  int exit_now = kExitOk;
  const std::optional<RunOptions> options = parse(args, exit_now);
  if (!options) return exit_now;
  return report(*options, run(*options));
}

}  // namespace rsms::cli
