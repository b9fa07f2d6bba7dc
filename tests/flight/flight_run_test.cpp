// rsms-flight runs the roles of a deployment file (flight/flight_chain.hpp), as a real process on real
// pseudo-terminals: this test plays the hardware the file names — the trigger unit (TriggerUnitModel's reports on
// its tty) and two smart cameras (frame_codec frames of the virtual rig's projected blobs on theirs), paced at the
// rotor's 293 rpm — and reads BladeState from rsms-flight with a DDS reader of its own (own domain and partition,
// loopback). Every trigger the unit fired gives one BladeState: VALID where both frames came, MISSING where none
// did or the trigger's report was lost (its frames are then counted as frames of no trigger), not VALID with one
// camera's frame. SIGTERM stops it cleanly. The test may use ground code (the rig's projection); rsms-flight may not.
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_report_codec.hpp"
#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/topics.hpp"
#include "platform/dds/typed_reader.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "simulation/projected_blob_source.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rsms::acquisition::FiredTrigger;

// A pseudo-terminal named `name` in `dir`, raw on both sides (no echo back into the writer's master).
struct Pty {
  int master = -1, slave = -1;
  Pty(const fs::path& dir, const char* name) {
    char path[256] = {};
    EXPECT_EQ(openpty(&master, &slave, path, nullptr, nullptr), 0);
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    fs::create_symlink(path, dir / name);
  }
  ~Pty() {
    ::close(master);
    ::close(slave);
  }
  void write_all(const std::byte* p, std::size_t n) const {
    while (n > 0) {
      const ssize_t w = ::write(master, p, n);
      ASSERT_GT(w, 0);
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
};

// What the trigger unit fires in `seconds` at 293 rpm, 7/rev (its firmware model, the 1/rev pulses on time).
std::vector<FiredTrigger> fire(double seconds) {
  rsms::acquisition::TriggerUnitModel tg;
  const std::chrono::nanoseconds period(static_cast<std::int64_t>(60.0e9 / 293.0));
  std::vector<FiredTrigger> out;
  for (int r = 0; r * period < std::chrono::duration<double>(seconds); ++r) {
    while (auto f = tg.poll(r * period)) out.push_back(*f);
    tg.on_pulse(r * period);
  }
  return out;
}

// The bench of one blade: the three ptys the deployment file names, the rig's calibration and target files, and the
// file itself (role all, its own DDS domain and partition).
struct Bench {
  fs::path dir;
  std::unique_ptr<Pty> trigger, left, right;
  int domain = 0;
  std::string partition;
  std::string deploy;
  rsms::simulation::VirtualInstallation rig = rsms::simulation::default_virtual_installation();

  explicit Bench(int salt) {
    char templ[] = "/tmp/rsms-flight-run-XXXXXX";
    dir = mkdtemp(templ);
    trigger = std::make_unique<Pty>(dir, "ttyTRIGGER");
    left = std::make_unique<Pty>(dir, "ttyLEFT");
    right = std::make_unique<Pty>(dir, "ttyRIGHT");
    rsms::estimation::save_calibration((dir / "calib.yaml").string(), rig.stereo);
    rsms::estimation::save_target((dir / "target.yaml").string(),
                                  rsms::simulation::target_for(rig, rsms::estimation::Pattern::C));
    domain = 60 + static_cast<int>((getpid() + salt) % 150);
    partition = "rsms-flight-run-" + std::to_string(getpid()) + "-" + std::to_string(salt);
    deploy = (dir / "deploy.yaml").string();
    std::ofstream(deploy) << "%YAML:1.0\n---\nrole: all\ndds_domain: " << domain << "\ndds_partition: " << partition
                          << "\ntrigger:\n  device: ttyTRIGGER\nblades:\n"
                             "  - blade_id: 0\n    calibration: calib.yaml\n    target: target.yaml\n"
                             "    left:\n      device: ttyLEFT\n    right:\n      device: ttyRIGHT\n";
  }
  ~Bench() { fs::remove_all(dir); }

  // The hardware, paced at the rotor: every report on the trigger tty, 3 ms later both cameras' frames (they come
  // after the report on the aircraft too: the camera's processing and its longer frame). Trigger 20's report is
  // corrupted on the line, trigger 30 has no frames, trigger 40 the right camera's only.
  void play(const std::vector<FiredTrigger>& fired) const {
    rsms::simulation::ProjectedBlobSource source(rig, rsms::estimation::Pattern::C, rsms::simulation::BladeMotion{},
                                                 rsms::simulation::RotorSpeedProfile(293.0), 0ns, 0.05, 7);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < fired.size(); ++i) {
      const FiredTrigger& f = fired[i];
      std::this_thread::sleep_until(start + f.trigger.time);
      std::byte report[rsms::acquisition::kTriggerFrameBytes];
      ASSERT_EQ(encode_trigger_report(f.report, report), sizeof report);
      if (i == 20) report[12] ^= std::byte{0x40};  // a bit error in the counter: the CRC refuses the report
      trigger->write_all(report, sizeof report);
      std::this_thread::sleep_for(3ms);
      for (std::uint8_t cam = 0; cam < 2; ++cam) {
        if (i == 30 || (i == 40 && cam == 0)) continue;
        rsms::acquisition::CameraFrame frame;
        frame.camera_id = cam;
        frame.frame_counter = f.report.counter;  // the cameras count the trigger pulses, as the unit does
        frame.trigger_index = f.report.k;
        source(f.trigger, cam, frame);
        std::byte bytes[rsms::acquisition::kMaxFrameBytes];
        const std::size_t n = encode_frame(frame, bytes);
        ASSERT_GT(n, 0U);
        (cam == 0 ? *left : *right).write_all(bytes, n);
      }
    }
  }
};

// BladeState as a subscriber of this test receives it, on the bench's domain and partition.
class BladeStates {
 public:
  explicit BladeStates(const Bench& bench)
      : participant_(options(bench)),
        reader_(participant_, rsms::dds::kBladeStateTopic,
                {[this](rsms::BladeState&& s) {
                   const std::lock_guard lock(mutex_);
                   states_.push_back(std::move(s));
                 },
                 {}}) {}
  bool wait_matched() const {
    for (int i = 0; i < 200 && reader_.matched_writers() == 0; ++i) std::this_thread::sleep_for(50ms);
    return reader_.matched_writers() > 0;
  }
  // Waits (bounded) for `n` states; returns them sorted by seq_no. A complete sample is out as soon as both frames
  // are in, a MISSING one at its timeout: the order is the acquisition's, not the triggers'.
  std::vector<rsms::BladeState> wait_for(std::size_t n) {
    for (int i = 0; i < 100; ++i) {
      {
        const std::lock_guard lock(mutex_);
        if (states_.size() >= n) break;
      }
      std::this_thread::sleep_for(50ms);
    }
    const std::lock_guard lock(mutex_);
    std::vector<rsms::BladeState> got = states_;
    std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.seq_no() < b.seq_no(); });
    return got;
  }

 private:
  static rsms::dds::ParticipantOptions options(const Bench& bench) {
    rsms::dds::ParticipantOptions o;
    o.domain_id = bench.domain;
    o.partition = bench.partition;
    o.name = "flight-run-test";
    return o;
  }
  rsms::dds::DdsParticipant participant_;
  std::mutex mutex_;
  std::vector<rsms::BladeState> states_;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader_;
};

// The acquisition's summary line: "... records (paired P, missing M), frames of no trigger F".
struct AcquisitionCounts {
  long paired = -1, missing = -1, frames_of_no_trigger = -1;
};
AcquisitionCounts acquisition_counts(const std::string& output) {
  static const std::regex line(R"(records \(paired ([0-9]+), missing ([0-9]+)\), frames of no trigger ([0-9]+))");
  std::smatch m;
  if (!std::regex_search(output, m, line)) return {};
  return {std::stol(m[1]), std::stol(m[2]), std::stol(m[3])};
}

// The test fires 3 triggers that cannot pair (20, 30: no frames or a lost report; 40: one camera's frame) and sends
// 2 frames of no trigger (the lost report's). A frame the host took longer than the pairing timeout to read (a
// loaded machine: the CI's ASan phase runs this beside other tests) ends its trigger's sample one camera short and
// is itself counted as a frame of no trigger: such late frames are allowed, but each must show in all three of the
// process's counts, so a frame lost without a count still fails.
constexpr long kUnpairable = 3;
constexpr long kFramesOfNoTriggerSent = 2;
constexpr const char* kLate = "no frame within the timeout";  // the assembler's reason, per camera

// Every trigger the unit fired, once, by its counter: VALID with both frames, MISSING with none or a lost report,
// neither with one camera's frame, or short by late frames; returns how many samples and frames came late.
struct Late {
  long samples = 0, frames = 0;
};
Late expect_one_state_per_trigger(const std::vector<rsms::BladeState>& got, const std::vector<FiredTrigger>& fired) {
  EXPECT_EQ(got.size(), fired.size());
  Late late;
  for (std::size_t i = 0; i < std::min(got.size(), fired.size()); ++i) {
    EXPECT_EQ(got[i].seq_no(), fired[i].report.counter) << i;
    EXPECT_EQ(got[i].k(), fired[i].report.k) << i;
    EXPECT_EQ(got[i].revolution(), fired[i].report.revolution) << i;
    if (i == 20 || i == 30) {
      EXPECT_EQ(got[i].status(), rsms::sample_status::MISSING) << i << ": " << got[i].reason();
    } else if (i == 40) {
      EXPECT_NE(got[i].status(), rsms::sample_status::VALID) << i;
      EXPECT_NE(got[i].status(), rsms::sample_status::MISSING) << i;
    } else if (const std::string reason = got[i].reason().to_string();
               got[i].status() != rsms::sample_status::VALID && reason.find(kLate) != std::string::npos) {
      ++late.samples;
      for (auto at = reason.find(kLate); at != std::string::npos; at = reason.find(kLate, at + 1)) ++late.frames;
      std::cout << "late frame at trigger " << i << ": " << got[i].reason() << "\n";
    } else {
      EXPECT_EQ(got[i].status(), rsms::sample_status::VALID) << i << ": " << got[i].reason();
    }
  }
  return late;
}

// The acquisition's counts agree with what was fired and sent, late frames included.
void expect_counts_account_for(const std::string& output, std::size_t triggers, Late late) {
  const AcquisitionCounts c = acquisition_counts(output);
  EXPECT_EQ(c.paired, static_cast<long>(triggers) - kUnpairable - late.samples) << output;
  EXPECT_EQ(c.missing, kUnpairable + late.samples) << output;
  EXPECT_EQ(c.frames_of_no_trigger, kFramesOfNoTriggerSent + late.frames) << output;
  EXPECT_LE(late.samples, 5) << "more than 5 of " << triggers << " triggers short of a late frame: " << output;
}

TEST(FlightRun, TheRolesRunFromTheDeploymentFileAndEveryReportedTriggerGivesOneBladeState) {
  RSMS_VERIFIES("LLR-DEP-022", "LLR-DEP-023", "LLR-ACQ-032", "HLR-DEP-003", "HLR-ACT-001");
  const Bench bench(91);
  BladeStates states(bench);
  rsms::test::ChildProcess flight(RSMS_FLIGHT_PATH, {"--config", bench.deploy});
  ASSERT_TRUE(flight.wait_for_output("rsms-flight: running", 20.0)) << flight.output_so_far();
  EXPECT_NE(
      flight.output_so_far().find("trigger unit on serial " + (bench.dir / "ttyTRIGGER").string() + " 115200 8N1"),
      std::string::npos)
      << flight.output_so_far();
  ASSERT_TRUE(states.wait_matched());
  std::this_thread::sleep_for(300ms);  // the links open (the components start on their strands)

  const std::vector<FiredTrigger> fired = fire(3.0);
  ASSERT_GT(fired.size(), 60U);
  bench.play(fired);
  const std::vector<rsms::BladeState> got = states.wait_for(fired.size());  // the last one's frames are in
  flight.signal(SIGTERM);
  const auto result = flight.wait(20.0);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  std::cout << result.output;  // its summary, for the log of the run
  EXPECT_NE(result.output.find("rsms-flight: signal 15: stopping"), std::string::npos) << result.output;
  // The process's own accounting: one rejected report, its trigger filled in, two frames of no trigger.
  EXPECT_NE(
      result.output.find("rsms-flight: trigger link: " + std::to_string(fired.size() - 1) + " reports, 1 rejected; " +
                         std::to_string(fired.size()) + " triggers (1 filled for lost reports, 0 refused)"),
      std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("rsms-flight: acquisition: " + std::to_string(fired.size()) + " triggers, " +
                               std::to_string(fired.size()) + " records (paired "),
            std::string::npos)
      << result.output;
  expect_counts_account_for(result.output, fired.size(), expect_one_state_per_trigger(got, fired));
}

// The same file run as two processes: --role acquisition (the links, StereoCentroids on the bus) and --role estimation
// (StereoCentroids from the bus to the blade's estimation by blade id, BladeState out); SIGINT stops both cleanly.
TEST(FlightRun, AcquisitionAndEstimationRolesInTwoProcessesGiveOneBladeStatePerTrigger) {
  RSMS_VERIFIES("LLR-DEP-022", "LLR-DEP-023", "LLR-ACQ-032", "HLR-DEP-003");
  const Bench bench(53);
  BladeStates states(bench);
  rsms::test::ChildProcess estimation(RSMS_FLIGHT_PATH, {"--config", bench.deploy, "--role", "estimation"});
  rsms::test::ChildProcess acquisition(RSMS_FLIGHT_PATH, {"--config", bench.deploy, "--role", "acquisition"});
  ASSERT_TRUE(estimation.wait_for_output("rsms-flight: running", 20.0)) << estimation.output_so_far();
  ASSERT_TRUE(acquisition.wait_for_output("rsms-flight: running", 20.0)) << acquisition.output_so_far();
  EXPECT_NE(estimation.output_so_far().find("role estimation_primary"), std::string::npos)
      << estimation.output_so_far();
  EXPECT_EQ(estimation.output_so_far().find("trigger unit on"), std::string::npos) << estimation.output_so_far();
  ASSERT_TRUE(states.wait_matched());
  std::this_thread::sleep_for(1500ms);  // discovery between the two processes (announcements every second)

  const std::vector<FiredTrigger> fired = fire(3.0);
  bench.play(fired);
  const std::vector<rsms::BladeState> got = states.wait_for(fired.size());
  acquisition.signal(SIGINT);
  const auto acq = acquisition.wait(20.0);
  estimation.signal(SIGINT);
  const auto est = estimation.wait(20.0);
  EXPECT_EQ(acq.exit_code, 0) << acq.output;
  EXPECT_EQ(est.exit_code, 0) << est.output;
  std::cout << acq.output << est.output;
  EXPECT_NE(acq.output.find("centroids published " + std::to_string(fired.size())), std::string::npos) << acq.output;
  EXPECT_NE(est.output.find("rsms-flight: estimation 0: " + std::to_string(fired.size()) + " samples"),
            std::string::npos)
      << est.output;
  expect_counts_account_for(acq.output, fired.size(), expect_one_state_per_trigger(got, fired));
}

// --role health: the health component alone, on the bus, with the file's health keys (a 0.2 s window): its
// HealthStatus comes within a few windows; SIGTERM stops it cleanly.
TEST(FlightRun, TheHealthRoleAlonePublishesHealthStatusWithTheFilesWindow) {
  RSMS_VERIFIES("LLR-DEP-022", "LLR-DEP-023");
  const Bench bench(29);
  std::ofstream(bench.deploy, std::ios::app) << "health:\n  window_s: 0.2\n";
  rsms::dds::ParticipantOptions o;
  o.domain_id = bench.domain;
  o.partition = bench.partition;
  rsms::dds::DdsParticipant participant(o);
  std::mutex mutex;
  std::vector<std::string> components;
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> reader(participant, rsms::dds::kHealthStatusTopic,
                                                              {[&](rsms::HealthStatus&& h) {
                                                                 const std::lock_guard lock(mutex);
                                                                 components.push_back(h.component_name().to_string());
                                                               },
                                                               {}});
  rsms::test::ChildProcess health(RSMS_FLIGHT_PATH, {"--config", bench.deploy, "--role", "health"});
  ASSERT_TRUE(health.wait_for_output("rsms-flight: running", 20.0)) << health.output_so_far();
  const auto start = std::chrono::steady_clock::now();
  std::size_t heard = 0;
  while (std::chrono::steady_clock::now() - start < 10s) {
    {
      const std::lock_guard lock(mutex);
      heard = static_cast<std::size_t>(std::count(components.begin(), components.end(), "health"));
    }
    if (heard >= 3) break;
    std::this_thread::sleep_for(50ms);
  }
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  health.signal(SIGTERM);
  const auto result = health.wait(20.0);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("rsms-flight: role health"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("trigger unit on"), std::string::npos) << result.output;  // no link opened
  // Three periodic publications of its own state: about 0.6 s with the file's 0.2 s window, at least 2.9 s with the
  // default 1 s one (the first comes one window after the start, before "running"); 2.5 s tells them apart with room
  // for a loaded machine.
  EXPECT_GE(heard, 3U) << "after " << waited_s << " s";
  EXPECT_LT(waited_s, 2.5) << "the file's health.window_s was not taken";
  std::cout << "health role: 3 HealthStatus of \"health\" after " << waited_s << " s\n";
}

// A calibration file that does not load refuses the start (exit 1), naming the file, before any link is opened.
TEST(FlightRun, ACalibrationThatDoesNotLoadRefusesTheStartNamingTheFile) {
  RSMS_VERIFIES("LLR-DEP-022", "HLR-DEP-001");
  char templ[] = "/tmp/rsms-flight-bad-XXXXXX";
  const fs::path dir = mkdtemp(templ);
  const Pty trigger(dir, "ttyTRIGGER"), left(dir, "ttyLEFT"), right(dir, "ttyRIGHT");
  const auto rig = rsms::simulation::default_virtual_installation();
  rsms::estimation::save_target((dir / "target.yaml").string(),
                                rsms::simulation::target_for(rig, rsms::estimation::Pattern::C));
  std::ofstream(dir / "calib.yaml") << "%YAML:1.0\n---\nimage_width: 640\n";  // readable, not a calibration
  std::ofstream(dir / "deploy.yaml") << "%YAML:1.0\n---\ndds_domain: " << 60 + (getpid() + 17) % 150
                                     << "\ndds_partition: rsms-flight-bad-" << getpid()
                                     << "\ntrigger:\n  device: ttyTRIGGER\nblades:\n"
                                        "  - calibration: calib.yaml\n    target: target.yaml\n"
                                        "    left:\n      device: ttyLEFT\n    right:\n      device: ttyRIGHT\n";
  const auto run = rsms::test::run_process(RSMS_FLIGHT_PATH, {"--config", (dir / "deploy.yaml").string()});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find((dir / "calib.yaml").string()), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("rsms-flight: running"), std::string::npos) << run.output;
  const auto role =
      rsms::test::run_process(RSMS_FLIGHT_PATH, {"--config", (dir / "deploy.yaml").string(), "--role", "pilot"});
  EXPECT_EQ(role.exit_code, 2) << role.output;
  EXPECT_NE(role.output.find("--role must be all, acquisition, estimation or health (got 'pilot')"), std::string::npos)
      << role.output;
  fs::remove_all(dir);
}

}  // namespace
