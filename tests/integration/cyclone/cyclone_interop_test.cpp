// Interoperability: a Cyclone DDS 0.10 reader (another vendor, C API, types from Cyclone's idlc on our IDL)
// receives BladeState samples written by RSMS's Fast DDS writer with the project's profiles, field for field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <future>
#include <sstream>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using namespace std::chrono_literals;

TEST(CycloneInterop, CycloneReaderReceivesFastDdsBladeStates) {
  RSMS_VERIFIES("HLR-IF-001", "LLR-DDS-005");
  rsms::dds::ParticipantOptions options;
  options.domain_id = 60 + static_cast<int>(getpid() % 150);
  options.partition = "rsms-interop-" + std::to_string(getpid());
  options.name = "interop-writer";
  rsms::dds::DdsParticipant participant(options);
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(participant, rsms::dds::kBladeStateTopic, 10);

  // The reader runs as its own process, as an integrator's would; it wants 50 samples within 20 s.
  auto reader = std::async(std::launch::async, [&] {
    return rsms::test::run_process(RSMS_CYCLONE_READER_PATH,
                                   {std::to_string(options.domain_id), options.partition, "50", "20"});
  });
  // Publish until the reader has finished (it exits after 50 samples or its timeout), at 100 Hz.
  std::uint64_t seq = 0;
  while (reader.wait_for(10ms) != std::future_status::ready && seq < 2500) {
    rsms::BladeState s;
    s.blade_id(3);
    s.seq_no(seq);
    s.k(static_cast<std::uint16_t>(seq % 7));
    s.lag_deg(-1.25);
    s.flap_deg(4.0 + 0.001 * static_cast<double>(seq));
    s.pitch_deg(12.5);
    s.status(rsms::sample_status::RECOVERED);
    s.disks_used(7);
    s.dropped_disk('C');
    s.reason("disk C inconsistent");
    writer.write(s);
    ++seq;
  }
  const auto result = reader.get();
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("summary received=50"), std::string::npos) << result.output;
  // Every field arrives as written: check one line in full.
  std::istringstream lines(result.output);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_NE(line.find("blade=3 "), std::string::npos) << line;
  EXPECT_NE(line.find(" lag=-1.250000000 "), std::string::npos) << line;
  EXPECT_NE(line.find(" pitch=12.500000000 "), std::string::npos) << line;
  EXPECT_NE(line.find(" status=1 disks=7 dropped=C reason=disk C inconsistent"), std::string::npos) << line;
}

TEST(CycloneInterop, CycloneReaderReceivesBladeStatesFromARunningRsmsRun) {
  RSMS_VERIFIES("HLR-IF-001", "LLR-DDS-005", "LLR-RUN-001");
  const std::string domain = std::to_string(60 + (getpid() + 53) % 150);
  const std::string partition = "rsms-interop-run-" + std::to_string(getpid());
  rsms::test::ChildProcess run(RSMS_CLI_PATH,
                               {"run", "--duration", "12", "--domain", domain, "--partition", partition, "--quiet"});
  const auto reader = rsms::test::run_process(RSMS_CYCLONE_READER_PATH, {domain, partition, "70", "20"});
  run.signal(SIGINT);
  const auto run_result = run.wait(20);
  ASSERT_EQ(reader.exit_code, 0) << reader.output << "\n--- rsms run:\n" << run_result.output;
  EXPECT_NE(reader.output.find("summary received=70"), std::string::npos) << reader.output;
  // Ten revolutions of trimmed flight: VALID samples with flap inside the rotor model's 1/rev band.
  std::istringstream lines(reader.output);
  std::string line;
  int valid = 0;
  while (std::getline(lines, line)) {
    double flap = 0;
    int status = -1;
    const auto f = line.find(" flap=");
    const auto s = line.find(" status=");
    if (f == std::string::npos || s == std::string::npos) continue;
    flap = std::stod(line.substr(f + 6));
    status = std::stoi(line.substr(s + 8));
    if (status == 0) {
      ++valid;
      EXPECT_GT(flap, 1.0) << line;
      EXPECT_LT(flap, 7.0) << line;
    }
  }
  EXPECT_GE(valid, 60);
  EXPECT_EQ(run_result.exit_code, 0) << run_result.output;  // SIGINT: a clean stop with counters that add up
}
