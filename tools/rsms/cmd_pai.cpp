// rsms pai: a separate process in the role of the Pilot Acoustic Indicator. It subscribes to BladeState,
// RotorHarmonics and HealthStatus and shows, per revolution, flap mean, beta_1c, beta_1s, tip-path-plane
// tilt, sample quality and health, live; it says plainly when no publisher is there or the data stop.
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "tools/pai/pai_model.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

namespace {

std::string summary_json(const pai::PaiSummary& s) {
  return "{\"revolutions_seen\": " + std::to_string(s.revolutions_seen) +
         ", \"samples_seen\": " + std::to_string(s.samples_seen) +
         ", \"samples\": {\"valid\": " + std::to_string(s.samples.valid) +
         ", \"recovered\": " + std::to_string(s.samples.recovered) +
         ", \"degraded\": " + std::to_string(s.samples.degraded) +
         ", \"invalid\": " + std::to_string(s.samples.invalid) + ", \"missing\": " + std::to_string(s.samples.missing) +
         "}, \"deadline_misses\": " + std::to_string(s.deadline_misses) +
         ", \"publishers_lost\": " + std::to_string(s.publishers_lost) + "}\n";
}

}  // namespace

int run_pai(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("duration", po::value<double>()->default_value(0.0)->value_name("S"),
                        "stop after S seconds (0: run until Ctrl-C)");
  add_json_option(options, "write the summary (revolutions and samples seen) to FILE");
  add_quiet_option(options, "no line per revolution or event (the summary only)");
  add_dds_options(options, "pai");
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "pai",
      "The Pilot Acoustic Indicator stand-in: per revolution flap mean, beta_1c, beta_1s, tip-path-plane tilt,\n"
      "sample quality and health, live, from a running `rsms run` on this machine (no configuration needed).\n"
      "Exit 0 when samples were received, 1 when none arrived.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const double duration_s = vm["duration"].as<double>();
  if (duration_s < 0) throw UsageError{"--duration must be >= 0 (got " + std::to_string(duration_s) + ")"};

  platform::Runtime runtime(1);
  auto strand = runtime.make_strand();
  pai::PaiModel model;
  const bool quiet = given(vm, "quiet");
  auto print = [quiet](const pai::PaiModel::Lines& lines) {
    if (quiet) return;
    for (const auto& line : lines) std::cout << line << "\n";
    if (!lines.empty()) std::cout.flush();
  };
  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-pai");
  dds::DdsParticipant participant(dds_options);

  // DDS threads only post: the model is touched on the strand alone.
  auto on_event = [&](const dds::BusEvent& e) {
    boost::asio::post(strand, [&model, &print, e] { print(model.on_bus_event(e)); });
  };
  dds::TypedReader<BladeStatePubSubType> states(
      participant, dds::kBladeStateTopic,
      {[&](BladeState&& s) { boost::asio::post(strand, [&model, &print, s] { print(model.on_blade_state(s)); }); },
       on_event});
  dds::TypedReader<RotorHarmonicsPubSubType> harmonics(
      participant, dds::kRotorHarmonicsTopic,
      {[&](RotorHarmonics&& h) { boost::asio::post(strand, [&model, &print, h] { print(model.on_harmonics(h)); }); },
       on_event});
  dds::TypedReader<HealthStatusPubSubType> health(
      participant, dds::kHealthStatusTopic,
      {[&](HealthStatus&& h) { boost::asio::post(strand, [&model, &print, h] { print(model.on_health(h)); }); },
       on_event});

  std::cout << "rsms pai: listening on DDS domain " << dds_options.domain_id << security_note(dds_options);
  if (duration_s > 0) {
    std::cout << " for " << duration_s << " s\n";
  } else {
    std::cout << " (Ctrl-C to stop)\n";
  }
  const auto start = std::chrono::steady_clock::now();
  boost::asio::steady_timer tick(strand);
  std::function<void()> schedule_tick = [&] {
    tick.expires_after(std::chrono::milliseconds(500));
    tick.async_wait([&](const boost::system::error_code& error) {
      if (error) return;
      print(model.on_tick(std::chrono::steady_clock::now() - start));
      schedule_tick();
    });
  };
  schedule_tick();
  runtime.on_termination_signal([&](int) { runtime.stop(); });
  if (duration_s > 0) {
    runtime.run(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(duration_s)));
  } else {
    runtime.run();
  }

  const auto& s = model.summary();
  std::cout << "rsms pai: " << s.revolutions_seen << " revolutions, " << s.samples_seen << " samples (valid "
            << s.samples.valid << ", recovered " << s.samples.recovered << ", degraded " << s.samples.degraded
            << ", invalid " << s.samples.invalid << ", missing " << s.samples.missing << "), " << s.deadline_misses
            << " deadline misses\n";
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream out(path);
    out << summary_json(s);
    if (!out) {
      std::cerr << "rsms pai: cannot write " << path << "\n";
      return kExitFailure;
    }
  }
  return s.samples_seen > 0 ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
