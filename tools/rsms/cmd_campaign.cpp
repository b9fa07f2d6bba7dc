// rsms campaign: the fault campaign on the virtual rig (issue 7 item 6). The whole chain of `rsms run` (rig,
// acquisition, estimation, health, on DDS) with the faults of a plan file injected at their times; every
// BladeState is checked against the rig's truth, and a judge (tools/campaign/campaign_observer.hpp) decides
// from what the system reported whether each fault was detected, how fast, and what became of the samples.
// A JSON report at the end; exit 0 only when nothing wrong was marked usable, the counters add up and every
// injected fault was detected. With "estimation killed" faults in the plan the estimation runs as processes of
// its own (`rsms estimation --role primary`/`backup`, children of the campaign) that the campaign SIGKILLs and
// restarts, and the judge and health take the BladeStates from the bus as any subscriber would. With a
// "network partition" in the plan (and root), the estimation processes run on a computer of their own in a
// network lab on this machine (tools/netlab/netns_lab.hpp: this process moves onto the acquisition computer),
// and the partition takes the estimation computer's link down, then up.
#include <boost/asio/steady_timer.hpp>

#include <unistd.h>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "components/estimation/estimation_component.hpp"
#include "health/health_component.hpp"
#include "health/health_config.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "tools/campaign/campaign_observer.hpp"
#include "tools/campaign/campaign_report.hpp"
#include "tools/campaign/estimation_processes.hpp"
#include "tools/netlab/netns_lab.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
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
using simulation::FaultKind;

constexpr auto kDiscoverySettle = std::chrono::milliseconds(1500);
// With estimation processes: their start and discovery before the first trigger, and the bus's last samples
// after the last one.
constexpr auto kProcessSettle = std::chrono::milliseconds(3000);
constexpr auto kProcessDrain = std::chrono::milliseconds(500);
constexpr double kProgressEveryS = 10.0;

// One switch of a fault: on at its start, off at its end.
struct FaultSwitch {
  double t_s;
  std::size_t occurrence;
  bool on;
};

// The network lab of a campaign with a partition: the estimation computer and this one (the acquisition's), on
// the reference installation's addresses (platform/dds/rsms_dds_profiles.xml).
const std::vector<netlab::NetnsLab::Host> kPartitionLab{{"estimation", "10.61.0.1"}, {"acquisition", "10.61.0.2"}};

// What this campaign can inject: the rig's faults, the estimation kills when estimation runs in processes, the
// network partition when those processes run on a computer of the lab.
struct Injectable {
  bool estimation_processes = false;
  bool network_lab = false;
  bool operator()(FaultKind kind) const {
    return simulation::is_rig_fault(kind) || (estimation_processes && kind == FaultKind::kEstimationKilled) ||
           (network_lab && kind == FaultKind::kNetworkPartition);
  }
};

std::vector<FaultSwitch> switches_of(const campaign::CampaignObserver& judge, const simulation::FaultPlan& plan,
                                     const Injectable& injectable) {
  std::vector<FaultSwitch> out;
  const auto& occ = judge.occurrences();
  for (std::size_t i = 0; i < occ.size(); ++i) {
    if (!injectable(plan.faults[occ[i].index].kind)) continue;
    out.push_back({occ[i].start_s, i, true});
    out.push_back({occ[i].end_s, i, false});
  }
  std::stable_sort(out.begin(), out.end(), [](const FaultSwitch& a, const FaultSwitch& b) { return a.t_s < b.t_s; });
  return out;
}

struct CampaignOptions {
  std::string faults_path;
  std::shared_ptr<const simulation::FaultPlan> plan;
  double duration_s = 0.0;
  tools::RunConfig config;  // the rig's, with the plan's faults
  std::string config_text;  // the file as given, or the defaults as YAML: what the session publishes
  std::string json_path;    // empty: no JSON report
  bool quiet = false;
  bool secure = false;  // --secure given
  dds::ParticipantOptions dds;
};

std::optional<CampaignOptions> parse(const std::vector<std::string>& args, int& exit_now) {
  po::options_description options("Options");
  options.add_options()(
      "faults", po::value<std::string>()->default_value(simulation::default_fault_plan_path())->value_name("FILE"),
      "fault plan YAML (keys in simulation/docs/faults.md)")(
      "duration", po::value<double>()->value_name("S"),
      "run for S seconds (default: one period of the plan; longer repeats it)")(
      "config", po::value<std::string>()->value_name("FILE"),
      "run configuration YAML of the rig (keys in tools/docs/run.md)");
  add_json_option(options, "write the JSON report to FILE");
  add_quiet_option(options, "no progress lines (the summary only)");
  add_dds_options(options, "campaign");
  static constexpr RenamedOption kRenamed[] = {{"report", "json"}};
  const auto parsed = parse_options(
      "campaign",
      "The fault campaign: the chain of `rsms run` on the virtual rig with the faults of a plan file injected at\n"
      "their times (camera stall, unplug, corruption, drops, sunlight, spurious blobs, missing disks, rpm steps\n"
      "and ramps, lost 1/rev pulses, the estimation process killed, and as root a network partition in a lab of\n"
      "network namespaces on this machine). Every BladeState is checked against the rig's truth; per fault the report\n"
      "says whether it was injected and detected, how fast, and what became of the samples. Exit 0 when nothing\n"
      "wrong was marked usable, the counters add up and every fault was injected (unless `optional: true` in the\n"
      "plan) and detected (unless it damaged nothing); else 1.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) {
    exit_now = *parsed.exit_now;
    return std::nullopt;
  }
  const auto& vm = parsed.values;
  CampaignOptions o;
  o.faults_path = vm["faults"].as<std::string>();
  require_readable_file("--faults", o.faults_path);
  o.plan = std::make_shared<const simulation::FaultPlan>(simulation::load_fault_plan(o.faults_path));
  o.duration_s = vm.count("duration") != 0 ? vm["duration"].as<double>() : o.plan->period_s;
  if (!(o.duration_s > 0.0 && o.duration_s <= 86400.0))
    throw UsageError{"--duration must be in (0, 86400] s (got " + std::to_string(o.duration_s) + ")"};
  o.config = tools::default_run_config();
  if (vm.count("config") != 0) {
    const std::string path = vm["config"].as<std::string>();
    require_readable_file("--config", path);
    o.config = tools::load_run_config(path);
    o.config_text = tools::read_text_file(path);
  }
  if (o.config_text.empty()) o.config_text = tools::to_yaml(o.config);
  o.config.rig.faults = o.plan;
  o.config.rig.fault_horizon_s = o.duration_s + 10.0;
  if (vm.count("json") != 0) o.json_path = vm["json"].as<std::string>();
  o.quiet = given(vm, "quiet");
  o.secure = vm.count("secure") != 0;
  const bool kills = std::any_of(o.plan->faults.begin(), o.plan->faults.end(),
                                 [](const simulation::Fault& f) { return f.kind == FaultKind::kEstimationKilled; });
  if (kills && o.secure)
    throw UsageError{"--secure with estimation processes (an estimation_killed fault) is not supported"};
  o.dds = dds_participant_options(vm, "rsms-campaign");
  return o;
}

// What the campaign found: the judge's report and the facts of the run it is judged with.
struct CampaignOutcome {
  campaign::CampaignReport report;
  campaign::RunFacts facts;
};

// Where the campaign's estimation runs, decided before any thread exists: in this process; in processes of its
// own when the plan kills it; and those on a computer of a network lab when the plan partitions the network
// (root, no --secure), this process moving onto the acquisition computer as a whole.
struct CampaignLayout {
  Injectable injectable;
  bool backup_needed = false;
  std::unique_ptr<netlab::NetnsLab> lab;
  std::string no_lab_reason;  // why there is no lab for a planned partition ("" when there is, or none planned)
  dds::ParticipantOptions dds;
};

CampaignLayout lay_out(const CampaignOptions& o) {
  CampaignLayout l;
  l.dds = o.dds;
  bool partition_planned = false;
  for (const auto& f : o.plan->faults) {
    partition_planned = partition_planned || f.kind == FaultKind::kNetworkPartition;
    if (f.kind != FaultKind::kEstimationKilled) continue;
    l.injectable.estimation_processes = true;
    l.backup_needed = l.backup_needed || f.with_backup;
  }
  if (!partition_planned) return l;
  l.no_lab_reason = o.secure ? "not with --secure" : netlab::NetnsLab::unavailable_reason();
  if (!l.no_lab_reason.empty()) return l;
  l.lab = std::make_unique<netlab::NetnsLab>("cmp" + std::to_string(getpid()), kPartitionLab);
  l.lab->enter("acquisition");
  l.dds.profile = "deployment";
  l.dds.interfaces = {l.lab->address("acquisition")};
  l.injectable.estimation_processes = l.injectable.network_lab = true;
  return l;
}

// The lines that say what this campaign is made of, before it starts.
void print_start(const CampaignOptions& o, const CampaignLayout& layout, const campaign::EstimationProcesses* processes,
                 const std::vector<std::string>& not_injected) {
  std::cout << "rsms campaign: " << o.faults_path << ": " << o.plan->faults.size() << " faults, period "
            << o.plan->period_s << " s, " << o.duration_s << " s on the virtual rig at " << o.config.rig.rpm
            << " rpm, DDS domain " << layout.dds.domain_id << security_note(layout.dds) << "\n";
  if (processes) {
    std::cout << "rsms campaign: estimation in processes of its own ("
              << (layout.backup_needed ? "primary and backup" : "primary") << "), their output in "
              << processes->log_dir() << "\n";
  }
  if (layout.lab) {
    std::cout << "rsms campaign: a network lab on this machine: the estimation on its own computer ("
              << layout.lab->address("estimation") << "), the rig, acquisition, health and judge on "
              << layout.lab->address("acquisition") << " (UDP, deployment profile); a partition takes the "
              << "estimation's link down\n";
  }
  if (!not_injected.empty()) {
    std::cout << "rsms campaign: not injected by this campaign (process-level faults"
              << (layout.no_lab_reason.empty() ? "" : "; the network partition: " + layout.no_lab_reason) << "):";
    for (const auto& n : not_injected) std::cout << " '" << n << "'";
    std::cout << "\n";
  }
  std::cout << std::flush;
}

// Where a fault acts: the rig's cameras and 1/rev pulses, the estimation processes, the lab's links.
struct FaultTargets {
  tools::SimulatedAcquisition& rig;
  campaign::EstimationProcesses* processes;               // with estimation processes, else null
  netlab::NetnsLab* lab;                                  // with the network lab, else null
  const tools::SimulatedAcquisitionOptions& rig_options;  // the rates a lifted fault returns to
  bool backup_needed;                                     // a backup estimation is restarted with the primary
};

// Switches `f` on or off where it acts. Blob-level and speed faults follow the plan by time inside the rig.
void switch_fault(const simulation::Fault& f, bool on, const FaultTargets& t) {
  auto& cam = t.rig.camera(f.camera);
  switch (f.kind) {
    case FaultKind::kCameraStall:
      cam.stall(on);
      break;
    case FaultKind::kCameraUnplug:
      if (on) cam.unplug(std::chrono::nanoseconds(static_cast<std::int64_t>(f.duration_s * 1e9)));
      break;
    case FaultKind::kByteCorruption:
      cam.set_fault_rates(on ? f.rate : t.rig_options.byte_error_rate, t.rig_options.drop_rate);
      break;
    case FaultKind::kFrameDrops:
      cam.set_fault_rates(t.rig_options.byte_error_rate, on ? f.rate : t.rig_options.drop_rate);
      break;
    case FaultKind::kLostPulses:
      t.rig.pulses().lose_pulses(on);
      break;
    case FaultKind::kEstimationKilled:  // the primary; without a backup every estimation process
      if (on) {
        t.processes->kill(f.with_backup ? std::vector<std::string>{"primary"}
                                        : std::vector<std::string>{"primary", "backup"});
      } else {
        t.processes->start("primary");
        if (t.backup_needed) t.processes->start("backup");
      }
      break;
    case FaultKind::kNetworkPartition:  // the estimation computer's cable, at the switch
      t.lab->set_link("estimation", !on);
      break;
    default:
      break;
  }
}

// Runs the campaign; nullopt when it was stopped before the rig started (nothing was judged).
std::optional<CampaignOutcome> run(CampaignOptions o) {
  const std::string& faults_path = o.faults_path;
  const auto& plan = o.plan;
  const double duration_s = o.duration_s;
  tools::RunConfig& config = o.config;
  const bool quiet = o.quiet;
  campaign::CampaignObserver judge(*plan, duration_s, config.rig.rpm);
  CampaignLayout layout = lay_out(o);
  const Injectable& injectable = layout.injectable;
  const bool backup_needed = layout.backup_needed;
  const std::unique_ptr<netlab::NetnsLab>& lab = layout.lab;
  const std::string& no_lab_reason = layout.no_lab_reason;
  const dds::ParticipantOptions& dds_options = layout.dds;
  const bool estimation_processes = injectable.estimation_processes;
  std::vector<std::string> not_injected;
  for (std::size_t i = 0; i < plan->faults.size(); ++i) {
    const simulation::Fault& f = plan->faults[i];
    if (injectable(f.kind)) continue;
    not_injected.push_back(f.name);
    judge.not_injectable(i, f.kind == FaultKind::kNetworkPartition
                                ? "the network partition's lab: " + no_lab_reason
                                : "a process-level fault this campaign cannot inject");
  }

  platform::Runtime runtime(1);  // one thread: the judge is only touched from the strands of this context
  dds::DdsParticipant participant(dds_options);
  const auto installation = simulation::default_virtual_installation();
  const auto target = simulation::target_for(installation, config.rig.pattern);
  const tools::SessionPublisher session(participant, "rsms-campaign", config, o.config_text, installation, target);

  std::unique_ptr<tools::SimulatedAcquisition> rig;  // made when discovery has settled: its t0 is the plan's
  auto seconds_since_t0 = [&](std::int64_t host_ns) {
    return rig ? static_cast<double>(host_ns - rig->t0().count()) * 1e-9 : 0.0;
  };
  auto now_s = [&] { return seconds_since_t0(acquisition::AcquisitionComponent::now().count()); };
  // The rig's ground truth of the camera faults: what each camera's frames became so far.
  auto rig_damage = [&] {
    campaign::RigDamage d;
    for (int c = 0; c < 2; ++c) {
      const simulation::CameraSendCounters n = rig->camera(c).log().counters();
      d[c] = {n.stalled, n.unplugged + n.lost_in_cable, n.corrupted, n.dropped};
    }
    return d;
  };

  // Health on a thread of its own, as in `rsms run`; what it publishes goes to the judge's strand.
  platform::Strand judge_strand = runtime.make_strand();
  tools::HealthThread health_thread;
  health::HealthComponent health(health_thread.make_strand(), participant, health::HealthConfig().component_options(),
                                 [&](const HealthStatus& h) {
                                   const double seen = now_s();
                                   boost::asio::post(judge_strand, [&, h, seen] { judge.on_health(h, seen); });
                                 });
  auto judge_sample = [&](const BladeState& s) {
    if (!rig) return;
    const simulation::BladePose truth = rig->truth().true_pose_at(std::chrono::nanoseconds(s.trigger_time_ns()));
    judge.on_sample(s, seconds_since_t0(s.trigger_time_ns()), now_s(),
                    {s.lag_deg() - truth.lag_deg, s.flap_deg() - truth.flap_deg, s.pitch_deg() - truth.pitch_deg});
  };
  // In this process: the estimation component hands its samples over directly. In processes: the bus.
  std::unique_ptr<estimation::EstimationComponent> estimation;
  std::unique_ptr<campaign::EstimationProcesses> processes;
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> states;
  std::unique_ptr<dds::TypedReader<RotorHarmonicsPubSubType>> harmonics;
  const platform::Strand estimation_strand = runtime.make_strand();
  if (!estimation_processes) {
    estimation = std::make_unique<estimation::EstimationComponent>(
        estimation_strand, participant,
        estimation::EstimationStage(estimation::SampleEstimator(installation.stereo, target), 7),
        estimation::EstimationRole::kPrimary,
        estimation::EstimationComponent::Observers{[&](const BladeState& s) {
                                                     health.post(s);
                                                     judge_sample(s);
                                                   },
                                                   [&](const RotorHarmonics& h) { judge.on_harmonics(h, now_s()); }});
  } else {
    std::vector<std::string> bus{"--domain", std::to_string(dds_options.domain_id)};
    if (!dds_options.partition.empty()) bus.insert(bus.end(), {"--partition", dds_options.partition});
    processes = std::make_unique<campaign::EstimationProcesses>(
        std::filesystem::read_symlink("/proc/self/exe").string(), bus, "/tmp/rsms-campaign-" + std::to_string(getpid()),
        lab ? lab->launcher("estimation") : std::vector<std::string>{});
    // Reader callbacks only post to the judge's strand (DDS threads do no work).
    states = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
        participant, dds::kBladeStateTopic,
        dds::TypedReader<BladeStatePubSubType>::Handlers{
            [&](BladeState&& s) { boost::asio::post(judge_strand, [&, s = std::move(s)] { judge_sample(s); }); }, {}});
    harmonics = std::make_unique<dds::TypedReader<RotorHarmonicsPubSubType>>(
        participant, dds::kRotorHarmonicsTopic,
        dds::TypedReader<RotorHarmonicsPubSubType>::Handlers{[&](RotorHarmonics&& h) {
                                                               boost::asio::post(judge_strand, [&, h = std::move(h)] {
                                                                 judge.on_harmonics(h, now_s());
                                                               });
                                                             },
                                                             {}});
    health.subscribe(participant, [&](const std::string& line) {
      if (!quiet) std::cout << "t = " << now_s() << " s: bus: " << line << "\n" << std::flush;
    });
    processes->start("primary");
    if (backup_needed) processes->start("backup");
  }
  dds::TypedWriter<StereoCentroidsPubSubType> centroids_writer(participant, dds::kStereoCentroidsTopic);

  print_start(o, layout, processes.get(), not_injected);

  // The fault switches, one timer walking the sorted list.
  const std::vector<FaultSwitch> switches = switches_of(judge, *plan, injectable);
  std::size_t next_switch = 0;
  boost::asio::steady_timer switch_timer(runtime.context());
  auto apply = [&](const FaultSwitch& sw) {
    // The switch's time is taken before it acts: killing and reaping processes can take hundreds of ms on a
    // loaded machine, and the triggers from here on are the fault's (a 3100 s soak left 28 triggers unaccounted
    // when the injection was stamped 0.7 s late, after two reaps).
    const double switched_s = now_s();
    const auto& occ = judge.occurrences()[sw.occurrence];
    const simulation::Fault& f = plan->faults[occ.index];
    switch_fault(f, sw.on, {*rig, processes.get(), lab.get(), config.rig, backup_needed});
    const campaign::RigDamage damaged = rig_damage();
    if (sw.on) {
      judge.injected(sw.occurrence, switched_s, damaged);
      if (!quiet) std::cout << "t = " << switched_s << " s: inject '" << f.name << "'\n" << std::flush;
    } else {
      judge.lifted(sw.occurrence, switched_s, damaged);
    }
  };
  std::function<void()> arm_switch = [&] {
    if (next_switch >= switches.size()) return;
    const auto due = rig->t0() + std::chrono::nanoseconds(static_cast<std::int64_t>(switches[next_switch].t_s * 1e9));
    switch_timer.expires_at(std::chrono::steady_clock::time_point(due));
    switch_timer.async_wait([&](const boost::system::error_code& ec) {
      if (ec) return;
      while (next_switch < switches.size() && switches[next_switch].t_s <= now_s()) apply(switches[next_switch++]);
      arm_switch();
    });
  };

  boost::asio::steady_timer progress(runtime.context()), drain(runtime.context());
  auto finish = [&](bool started) {
    switch_timer.cancel();
    progress.cancel();
    health.stop();
    if (!started) {
      runtime.stop();
      return;
    }
    rig->finish([&] {
      if (estimation) {
        estimation->finish([&] { runtime.stop(); });
        return;
      }
      // The last BladeStates are still on the bus; then the estimation processes stop (SIGTERM: clean DDS).
      drain.expires_after(kProcessDrain);
      drain.async_wait([&](const boost::system::error_code&) {
        processes->stop_all();
        runtime.stop();
      });
    });
  };
  std::function<void()> arm_progress = [&] {
    progress.expires_after(std::chrono::milliseconds(static_cast<int>(kProgressEveryS * 1000)));
    progress.async_wait([&](const boost::system::error_code& ec) {
      if (ec) return;
      const auto r = judge.report(0);
      std::cout << "t = " << static_cast<int>(now_s()) << " s: " << r.samples << " samples (valid " << r.statuses.valid
                << ", recovered " << r.statuses.recovered << ", degraded " << r.statuses.degraded << ", invalid "
                << r.statuses.invalid << ", missing " << r.statuses.missing << "), wrong " << r.wrong << ", faults "
                << next_switch / 2 << "/" << switches.size() / 2 << " switched, RSS "
                << tools::read_process_memory().rss_kb << " kB\n"
                << std::flush;
      arm_progress();
    });
  };
  // The rig's ground truth of the blob-level faults, frame by frame: the projected blobs (the rig's own source)
  // count each frame a fault changed; a frame whose call raised the count is a damaged one. The cameras make
  // their frames on this process's one-thread io_context, one at a time, so the count's step is that frame's.
  if (!config.rig.blob_source)
    config.rig.blob_source = [&](const acquisition::Trigger& t, std::uint8_t camera, acquisition::CameraFrame& f) {
      const simulation::ProjectedBlobSource& truth = rig->truth();
      const std::uint64_t before = truth.frames_faulted();
      truth(t, camera, f);
      if (truth.frames_faulted() == before) return;
      const double trigger_s = seconds_since_t0(t.time.count());
      boost::asio::post(judge_strand, [&judge, seq = t.seq_no, camera, trigger_s] {
        judge.on_damaged_frame(seq, camera, trigger_s);
      });
    };
  auto start = [&] {
    rig = std::make_unique<tools::SimulatedAcquisition>(
        runtime.context(), config.rig,
        [&](const StereoCentroids& s) {
          judge.on_trigger(s.seq_no(), seconds_since_t0(s.trigger_time_ns()), s.complete());
          centroids_writer.write(s);
          if (estimation) {
            estimation->post(s);
            health.post(s);  // in processes, health takes both topics from the bus
          }
        },
        [&](int camera, platform::LinkState state, const std::string& detail) {
          judge.on_link(camera, state == platform::LinkState::kOpen, detail, now_s());
        });
    tools::watch_chain(health, *rig, estimation ? &estimation_strand : nullptr);
    rig->start();
    health.start();
    arm_switch();
    if (!quiet) arm_progress();
  };
  RunSession run_session(runtime, processes ? kProcessSettle : kDiscoverySettle, duration_s, {start, finish});
  run_session.run();
  health_thread.stop();
  if (!rig) return std::nullopt;  // stopped before the rig started: nothing was judged
  judge.end_of_run(now_s(), rig_damage());

  const tools::ProcessMemory memory_end = tools::read_process_memory();
  const auto& audit = rig->audit().counters();
  CampaignOutcome outcome;
  campaign::RunFacts& facts = outcome.facts;
  facts.faults_file = faults_path;
  facts.duration_s = duration_s;
  facts.nominal_rpm = config.rig.rpm;
  facts.corrupted_frames_accepted = audit.camera[0].corrupted_accepted + audit.camera[1].corrupted_accepted;
  facts.unverifiable_frames = audit.camera[0].unverifiable + audit.camera[1].unverifiable;
  facts.rss_growth_kb = rss_growth_kb(run_session.memory_after_10s(), memory_end);
  facts.rss_peak_kb = memory_end.peak_kb;
  // The chain's counts, each from its own part: the judge checks them against each other (counters_add_up).
  const acquisition::AcquisitionCounters& acq = rig->final_counters();
  outcome.report = judge.report(campaign::ChainCounts{acq.trigger_generator.triggers, acq.samples, acq.missing,
                                                      audit.next_seq, audit.duplicate_seq});
  return outcome;
}

// The verdict per fault, the summary line and the JSON report; exit 0 only when the campaign passed.
int report(const CampaignOptions& o, const CampaignOutcome& outcome) {
  const campaign::CampaignReport& report = outcome.report;
  const campaign::RunFacts& facts = outcome.facts;
  const bool ok = campaign::passed(report, facts);
  for (const auto& f : report.faults) {
    std::printf("  %-28s %-18s %-15s %s%s\n", f.name.c_str(), f.kind.c_str(), f.verdict.c_str(),
                f.optional ? "(optional) " : "", f.outcome.c_str());
  }
  std::string completeness = report.complete ? "complete" : "NOT complete";
  for (const auto* list : {&report.not_injected, &report.not_scheduled}) {
    if (list->empty()) continue;
    completeness += list == &report.not_injected ? " (not injected:" : " (not scheduled:";
    for (const auto& n : *list) completeness += " '" + n + "'";
    completeness += ")";
  }
  std::printf(
      "rsms campaign: %llu triggers, %llu samples (valid %llu, recovered %llu, degraded %llu, invalid %llu, missing "
      "%llu), wrong %llu (max usable error %.3f deg), counters add up: %s, corrupted frames accepted %llu, "
      "unverifiable %llu, %s: %s\n",
      static_cast<unsigned long long>(report.triggers), static_cast<unsigned long long>(report.samples),
      static_cast<unsigned long long>(report.statuses.valid),
      static_cast<unsigned long long>(report.statuses.recovered),
      static_cast<unsigned long long>(report.statuses.degraded),
      static_cast<unsigned long long>(report.statuses.invalid),
      static_cast<unsigned long long>(report.statuses.missing), static_cast<unsigned long long>(report.wrong),
      report.max_usable_error_deg, report.counters_add_up ? "yes" : "NO",
      static_cast<unsigned long long>(facts.corrupted_frames_accepted),
      static_cast<unsigned long long>(facts.unverifiable_frames), completeness.c_str(), ok ? "PASSED" : "FAILED");
  for (const auto& m : report.counter_mismatches)
    std::printf("rsms campaign: the counters do not add up: %s\n", m.c_str());
  std::fflush(stdout);
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << campaign::to_json(report, facts);
    if (!out) {
      std::cerr << "rsms campaign: cannot write " << o.json_path << "\n";
      return kExitFailure;
    }
  }
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

int run_campaign(const std::vector<std::string>& args) {
  int exit_now = kExitOk;
  const std::optional<CampaignOptions> options = parse(args, exit_now);
  if (!options) return exit_now;
  const std::optional<CampaignOutcome> outcome = run(*options);
  return outcome ? report(*options, *outcome) : kExitFailure;
}

}  // namespace rsms::cli
