// `rsms run` publishes RotorState: the real process on its own DDS domain (loopback), a real subscriber in this
// process as an RSF computer would hold one. One RotorState per trigger, the statuses of a filter that converges,
// and the single-blade estimate against the rig's truth (its trimmed flight, simulation/rotor_model.hpp) within the
// state's own 4 sigma.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <vector>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "rsms_idl/RotorStatePubSubTypes.h"
#include "simulation/rotor_model.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace {

// One coordinate against its truth: the error in units of its own 1-sigma.
struct Check {
  double error_deg = 0.0;
  double sigma_deg = 0.0;
};

// x_0, x_1c, x_1s, x_2c, x_2s of one angle against the rig's harmonics (identical blades: the single-blade estimate
// of a five-blade rotor holds the mean and the first two harmonics, LLR-ROT-011), and the fixed-frame rates against
// zero (steady flapping has none).
void add_checks(const rsms::MultiBladeCoordinates& x, const rsms::simulation::HarmonicMotion& truth,
                std::vector<Check>& values, std::vector<Check>& rates) {
  ASSERT_EQ(x.cyclic_cos().size(), 2u);
  ASSERT_EQ(x.cyclic_sin().size(), 2u);
  const std::pair<const rsms::Coordinate*, double> pairs[] = {{&x.collective(), truth.mean_deg},
                                                              {&x.cyclic_cos()[0], truth.c1_deg},
                                                              {&x.cyclic_sin()[0], truth.s1_deg},
                                                              {&x.cyclic_cos()[1], truth.c2_deg},
                                                              {&x.cyclic_sin()[1], truth.s2_deg}};
  for (const auto& [c, t] : pairs) {
    values.push_back({c->value_deg() - t, c->sigma_deg()});
    rates.push_back({c->rate_deg_s(), c->rate_sigma_deg_s()});
  }
}

int beyond_4_sigma(const std::vector<Check>& checks) {
  int n = 0;
  for (const auto& c : checks) n += std::abs(c.error_deg) > 4.0 * c.sigma_deg ? 1 : 0;
  return n;
}

double rms_over_sigma(const std::vector<Check>& checks) {
  double sum = 0.0;
  for (const auto& c : checks) sum += (c.error_deg / c.sigma_deg) * (c.error_deg / c.sigma_deg);
  return checks.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(checks.size()));
}

}  // namespace

TEST(RunRotorState, EveryTriggerGivesARotorStateRightWithinItsOwnSigma) {
  RSMS_VERIFIES("LLR-ROT-050", "LLR-ROT-051", "HLR-RSF-001", "HLR-RSF-003");
  const std::string id = std::to_string(getpid());
  rsms::dds::ParticipantOptions options;
  options.domain_id = 60 + static_cast<int>((getpid() + 37) % 150);
  options.partition = "rsms-run-rotor-state-" + id;
  options.name = "rsf-computer";
  const std::string run_json = "/tmp/rsms-run-rotor-state-" + id + ".json";

  rsms::dds::DdsParticipant consumer(options);
  std::mutex mutex;
  std::vector<rsms::RotorState> states;
  rsms::dds::TypedReader<rsms::RotorStatePubSubType> reader(consumer, rsms::dds::kRotorStateTopic,
                                                            {[&](rsms::RotorState&& s) {
                                                               const std::lock_guard lock(mutex);
                                                               states.push_back(std::move(s));
                                                             },
                                                             {}});
  // The run lets discovery settle for 1.5 s before its first trigger: this reader, made first, is known by then.
  const auto run = rsms::test::run_process(
      RSMS_CLI_PATH, {"run", "--duration", "6", "--quiet", "--domain", std::to_string(options.domain_id), "--partition",
                      options.partition, "--json", run_json});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = rsms::test::read_text_file(run_json);
  const nlohmann::json j = rsms::test::parse_json(summary, run_json);
  std::remove(run_json.c_str());
  const long long triggers = j.at("triggers").get<long long>();
  const nlohmann::json& rotor = j.at("rotor_states");
  ASSERT_GT(triggers, 150) << summary;  // 6 s at 293 rpm and 7 per revolution: about 205
  // In the process: exactly one RotorState per trigger, each with one status.
  EXPECT_EQ(rotor.at("written").get<long long>(), triggers) << summary;
  EXPECT_EQ(rotor.at("valid").get<long long>() + rotor.at("recovered").get<long long>() +
                rotor.at("degraded").get<long long>() + rotor.at("invalid").get<long long>() +
                rotor.at("missing").get<long long>(),
            triggers)
      << summary;
  EXPECT_TRUE(j.at("counters_add_up").get<bool>()) << summary;
  EXPECT_NE(run.output.find(" rotor states (valid "), std::string::npos) << run.output;

  std::vector<rsms::RotorState> got;
  {
    const std::lock_guard lock(mutex);
    got = states;
  }
  // At the subscriber: every trigger's state once, in order, up to the last trigger (RELIABLE, VOLATILE).
  ASSERT_EQ(static_cast<long long>(got.size()), triggers);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].seq_no(), i);
    EXPECT_EQ(got[i].k(), i % 7);
    EXPECT_EQ(got[i].estimate(), rsms::rotor_estimate::SINGLE_BLADE_ESTIMATE);
    EXPECT_EQ(got[i].blade_count(), 5);
    ASSERT_EQ(got[i].blades().size(), 1u);
    EXPECT_EQ(got[i].blades()[0].blade_id(), 0);
    EXPECT_EQ(got[i].blades()[0].blade_status(), rsms::sample_status::VALID);  // the clean rig: every sample VALID
    EXPECT_EQ(got[i].status() == rsms::sample_status::VALID, got[i].reason().size() == 0)
        << i << ": " << got[i].reason();
  }

  // Statuses: INVALID while the filter converges (naming the coordinate and the bound), then VALID for good within two
  // revolutions.
  std::size_t first_valid = got.size();
  for (std::size_t i = 0; i < got.size() && first_valid == got.size(); ++i)
    if (got[i].status() == rsms::sample_status::VALID) first_valid = i;
  EXPECT_GE(first_valid, 1u);
  EXPECT_LE(first_valid, 14u);
  for (std::size_t i = 0; i < first_valid && i < got.size(); ++i) {
    EXPECT_EQ(got[i].status(), rsms::sample_status::INVALID) << i;
    // "pitch x_1s sigma 17.2 deg above 0.125": the coordinate, its sigma and the bound (max_usable_sigma).
    EXPECT_NE(std::string(got[i].reason()).find(" sigma "), std::string::npos) << i << ": " << got[i].reason();
    EXPECT_NE(std::string(got[i].reason()).find(" above 0.125"), std::string::npos) << i << ": " << got[i].reason();
  }
  for (std::size_t i = first_valid; i < got.size(); ++i)
    EXPECT_EQ(got[i].status(), rsms::sample_status::VALID) << i << ": " << got[i].reason();
  EXPECT_EQ(got.back().gated_samples(), 0u);

  // Against the truth: the rig's trimmed flight (`rsms run` without --config flies the default BladeMotion).
  const rsms::simulation::BladeMotion truth;
  std::vector<Check> values, rates;
  double worst_deg = 0.0;
  for (std::size_t i = first_valid; i < got.size(); ++i) {
    add_checks(got[i].flap(), truth.flap, values, rates);
    add_checks(got[i].lag(), truth.lag, values, rates);
    add_checks(got[i].pitch(), truth.pitch, values, rates);
  }
  for (const auto& c : values) worst_deg = std::max(worst_deg, std::abs(c.error_deg));
  ASSERT_GT(values.size(), 1000u);
  // LLR-ROT-021's bounds on the whole chain: at most 1 in 1,000 beyond 4 sigma, nothing above 0.25 deg, and a
  // sigma that is neither optimistic nor uselessly large.
  EXPECT_LE(beyond_4_sigma(values), static_cast<int>(values.size() / 1000));
  EXPECT_LE(beyond_4_sigma(rates), static_cast<int>(rates.size() / 1000));
  EXPECT_LT(worst_deg, 0.25);
  EXPECT_LT(rms_over_sigma(values), 1.0);
  EXPECT_GT(rms_over_sigma(values), 1.0 / 3.0);
  std::cout << "[ numbers ] rsms run, 7/rev, 0.05 px, " << got.size() << " RotorStates, first VALID at trigger "
            << first_valid << ": " << values.size() << " coordinates against the truth, RMS / sigma "
            << rms_over_sigma(values) << ", worst " << worst_deg << " deg, beyond 4 sigma " << beyond_4_sigma(values)
            << "; rates RMS / sigma " << rms_over_sigma(rates) << ", beyond 4 sigma " << beyond_4_sigma(rates) << "\n";
}

TEST(RunRotorState, ABadRotorStateConfigurationIsRefusedNamingFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-ROT-051", "HLR-CFG-001");
  const std::string path = "/tmp/rsms-run-rotor-state-bad-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "%YAML:1.0\n---\ngate_chi2: 0.5\n";
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--duration", "1", "--rotor-state-config", path});
  std::remove(path.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(path + ": gate_chi2 is out of bounds (0.5, expected [1, 1000] chi2)"), std::string::npos)
      << r.output;
  const auto missing = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--rotor-state-config", "/nonexistent/r.yaml"});
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/r.yaml"), std::string::npos) << missing.output;
}
