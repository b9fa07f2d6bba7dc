// rsms estimation: the estimation component in its own process. It takes StereoCentroids from the bus and
// writes BladeState and RotorHarmonics, as the primary or as a hot backup (exclusive ownership: subscribers
// see the primary's stream while it is alive, the backup's when it is not).
#include <chrono>
#include <fstream>
#include <iostream>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/estimation_component.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/rsms/realtime_option.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

int run_estimation(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("role", po::value<std::string>()->default_value("primary")->value_name("primary|backup"),
                        "primary or backup (ownership strength)")("calib", po::value<std::string>()->value_name("FILE"),
                                                                  "calibration file (default: the virtual rig's)")(
      "target", po::value<std::string>()->value_name("FILE"),
      "target file (default: the virtual rig's pattern C target)")(
      "triggers-per-rev", po::value<int>()->default_value(7)->value_name("N"), "N, triggers per revolution")(
      "duration", po::value<double>()->default_value(0.0)->value_name("S"),
      "stop after S seconds (0: run until Ctrl-C)");
  add_json_option(options, "write the sample counts to FILE at the end");
  add_quiet_option(options, "no line when it starts (the summary only)");
  add_dds_options(options, "estimation");
  add_realtime_option(options);
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "estimation",
      "The estimation component in its own process: StereoCentroids in, BladeState and RotorHarmonics out.\n"
      "--calib and --target go together.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string role_text = vm["role"].as<std::string>();
  if (role_text != "primary" && role_text != "backup") {
    throw UsageError{"--role must be primary or backup (got '" + role_text + "')"};
  }
  const double duration_s = vm["duration"].as<double>();
  if (duration_s < 0) throw UsageError{"--duration must be >= 0"};
  if ((vm.count("calib") != 0) != (vm.count("target") != 0)) {
    throw UsageError{"--calib and --target go together"};
  }
  estimation::StereoModel model;
  estimation::TargetModel target;
  if (vm.count("calib") != 0) {
    require_readable_file("--calib", vm["calib"].as<std::string>());
    require_readable_file("--target", vm["target"].as<std::string>());
    model = estimation::load_calibration(vm["calib"].as<std::string>());
    target = estimation::load_target(vm["target"].as<std::string>());
  } else {
    const auto rig = simulation::default_virtual_installation();
    model = rig.stereo;
    target = simulation::target_for(rig, estimation::Pattern::C);
  }

  apply_realtime_option(vm);  // before any participant or thread exists
  platform::Runtime runtime(1);
  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-estimation-" + role_text);
  dds::DdsParticipant participant(dds_options);
  estimation::EstimationComponent component(
      runtime.make_strand(), participant,
      estimation::EstimationStage(estimation::SampleEstimator(model, target), vm["triggers-per-rev"].as<int>()),
      role_text == "primary" ? estimation::EstimationRole::kPrimary : estimation::EstimationRole::kBackup);
  component.subscribe_to_centroids(participant);
  if (!given(vm, "quiet"))
    std::cout << "rsms estimation: " << role_text << " on DDS domain " << dds_options.domain_id
              << security_note(dds_options) << "\n"
              << std::flush;

  runtime.on_termination_signal([&](int) { runtime.stop(); });
  if (duration_s > 0) {
    runtime.run(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(duration_s)));
  } else {
    runtime.run();
  }
  const auto& c = component.counters();
  std::cout << "rsms estimation: " << c.triggers << " samples (valid " << c.valid << ", recovered " << c.recovered
            << ", degraded " << c.degraded << ", invalid " << c.invalid << ", missing " << c.missing << ")\n";
  if (vm.count("json") != 0) {
    std::ofstream out(vm["json"].as<std::string>());
    out << "{\"samples\": " << c.triggers << ", \"valid\": " << c.valid << ", \"recovered\": " << c.recovered
        << ", \"degraded\": " << c.degraded << ", \"invalid\": " << c.invalid << ", \"missing\": " << c.missing
        << ", \"harmonics_published\": " << c.harmonics_published << "}\n";
  }
  return kExitOk;
}

}  // namespace rsms::cli
