// DDS Security with real rsms processes (platform/dds/docs/security.md), each test on a PKI made for it by
// make_test_pki.sh: every component works in its own secured process; a participant without a certificate
// discovers and receives nothing; a valid identity without write permission gets no BladeState accepted, even
// with forged permissions; a loopback capture of a secured run holds no sample in plaintext (and one of an
// unsecured run does); bad security files stop a process before Fast DDS sees them, naming the file.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "tests/integration/security/test_pki.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

using namespace std::chrono_literals;

namespace {

using rsms::test::ChildProcess;
using rsms::test::read_json_file;
using rsms::test::read_text_file;
using rsms::test::run_process;
using rsms::test::TestPki;

int test_domain() { return 60 + static_cast<int>(getpid() % 150); }
std::string partition(const std::string& test) { return "rsms-sec-" + std::to_string(getpid()) + "-" + test; }
std::vector<std::string> bus(const std::string& test) {
  return {"--domain", std::to_string(test_domain()), "--partition", partition(test)};
}
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

rsms::dds::ParticipantOptions participant(const std::string& test, const std::string& name,
                                          const std::string& security_dir = {}, const std::string& role = {}) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = test_domain();
  o.partition = partition(test);
  o.name = name;
  o.security_dir = security_dir;
  o.security_role = role;
  return o;
}

rsms::BladeState blade_state(std::uint64_t seq) {
  rsms::BladeState s;
  s.blade_id(0);
  s.seq_no(seq);
  s.revolution(static_cast<std::uint32_t>(seq / 7));
  s.k(static_cast<std::uint16_t>(seq % 7));
  s.flap_deg(4.0 + 0.001 * static_cast<double>(seq));
  s.status(rsms::sample_status::VALID);
  s.disks_used(8);
  s.dropped_disk(' ');
  return s;
}

// Counts what discovery tells a participant: participants (SPDP) and remote writers and readers (SEDP).
struct DiscoveryCounter : eprosima::fastdds::dds::DomainParticipantListener {
  std::atomic<int> participants{0}, writers{0}, readers{0};
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
  // Remote endpoints only: Fast DDS also reports the participant's own.
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* self,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix == self->guid().guidPrefix) return;
    ++writers;
    add(info.info.topicName().to_string());
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* self,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix == self->guid().guidPrefix) return;
    ++readers;
    add(info.info.topicName().to_string());
  }
  std::string topics() const {
    const std::lock_guard lock(mutex);
    return "topics discovered: " + seen;
  }

 private:
  void add(const std::string& topic) {
    const std::lock_guard lock(mutex);
    seen += topic + " ";
  }
  mutable std::mutex mutex;
  std::string seen;
};

}  // namespace

TEST(SecureProcesses, EveryComponentRunsInItsOwnSecuredProcessWithItsOwnIdentity) {
  RSMS_VERIFIES("LLR-SEC-001", "LLR-SEC-002", "LLR-SEC-003", "HLR-SEC-001");
  const TestPki pki;
  const std::string id = std::to_string(getpid());
  const std::string acq_json = "/tmp/rsms-sec-acq-" + id + ".json";
  const std::string est_json = "/tmp/rsms-sec-est-" + id + ".json";
  const std::string pai_json = "/tmp/rsms-sec-pai-" + id + ".json";
  const std::string health_json = "/tmp/rsms-sec-health-" + id + ".json";
  const auto secured = with({"--secure", pki.dir()}, bus("components"));
  ChildProcess estimation(RSMS_CLI_PATH, with({"estimation", "--duration", "40", "--json", est_json}, secured));
  ChildProcess health(RSMS_CLI_PATH, with({"health", "--duration", "40", "--json", health_json}, secured));
  ChildProcess pai(RSMS_CLI_PATH, with({"pai", "--duration", "40", "--json", pai_json}, secured));
  ASSERT_TRUE(estimation.wait_for_output("(secured as estimation)", 10)) << estimation.output_so_far();
  ASSERT_TRUE(health.wait_for_output("(secured as health)", 10)) << health.output_so_far();
  ASSERT_TRUE(pai.wait_for_output("(secured as pai)", 10)) << pai.output_so_far();
  ChildProcess acquisition(
      RSMS_CLI_PATH,
      with({"acquisition", "--simulate", "--publish", "--duration", "40", "--json", acq_json}, secured));
  ASSERT_TRUE(acquisition.wait_for_output("rsms acquisition: simulated cameras on", 10)) << acquisition.output_so_far();
  std::this_thread::sleep_for(4s);
  acquisition.signal(SIGTERM);
  const auto acq = acquisition.wait(15);
  std::this_thread::sleep_for(1500ms);
  for (auto* p : {&estimation, &health, &pai}) p->signal(SIGTERM);
  const auto est = estimation.wait(15);
  const auto hlt = health.wait(15);
  const auto pai_result = pai.wait(15);
  EXPECT_EQ(acq.exit_code, 0) << acq.output;
  EXPECT_EQ(est.exit_code, 0) << est.output;
  EXPECT_EQ(hlt.exit_code, 0) << hlt.output;
  EXPECT_EQ(pai_result.exit_code, 0) << pai_result.output;

  const nlohmann::json acq_summary = read_json_file(acq_json), est_summary = read_json_file(est_json),
                       pai_summary = read_json_file(pai_json);
  const long long triggers = acq_summary.at("triggers").get<long long>();
  EXPECT_GT(triggers, 80);
  EXPECT_EQ(acq_summary.at("published").get<long long>(), acq_summary.at("samples").get<long long>());
  EXPECT_EQ(est_summary.at("samples").get<long long>(), triggers) << est_summary;
  EXPECT_GE(pai_summary.at("samples_seen").get<long long>(), triggers * 9 / 10) << pai_summary;
  EXPECT_NE(pai_result.output.find("health acquisition: OK"), std::string::npos) << pai_result.output;
  std::printf("secured components: %lld triggers; estimation %lld samples; pai %lld samples\n", triggers,
              est_summary.at("samples").get<long long>(), pai_summary.at("samples_seen").get<long long>());
  for (const auto& path : {acq_json, est_json, pai_json, health_json}) std::remove(path.c_str());
}

TEST(SecureProcesses, AParticipantWithoutCertificateDiscoversNoTopicAndReceivesNothing) {
  RSMS_VERIFIES("LLR-SEC-002", "HLR-SEC-001");
  const TestPki pki;
  // The control, in a process of its own: an authenticated reader with read permission hears the run.
  const std::string pai_json = "/tmp/rsms-sec-nocert-" + std::to_string(getpid()) + ".json";
  ChildProcess pai(RSMS_CLI_PATH, with({"pai", "--secure", pki.dir(), "--duration", "25", "--json", pai_json},
                                       bus("no-certificate")));
  ASSERT_TRUE(pai.wait_for_output("rsms pai: listening", 10)) << pai.output_so_far();
  DiscoveryCounter discovered;  // outlives the participant it listens to
  std::atomic<int> plain_samples{0};
  int plain_matched = 0, secured_writers = 0, secured_readers = 0, secured_run_samples = 0;
  {
    rsms::dds::DdsParticipant plain(participant("no-certificate", "rsms-test-unsecured"));
    // Mask none: discovery callbacks still come, and the reader keeps its own data callbacks.
    plain.participant()->set_listener(&discovered, eprosima::fastdds::dds::StatusMask::none());
    rsms::dds::TypedReader<rsms::BladeStatePubSubType> plain_reader(plain, rsms::dds::kBladeStateTopic,
                                                                    {[&](rsms::BladeState&&) { ++plain_samples; }, {}});
    ChildProcess run(RSMS_CLI_PATH,
                     with({"run", "--secure", pki.dir(), "--duration", "5", "--quiet"}, bus("no-certificate")));
    const auto result = run.wait(25);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    plain_matched = plain_reader.matched_writers();
    secured_writers = discovered.writers.load();
    secured_readers = discovered.readers.load();
    secured_run_samples = plain_samples.load();
    // The control of the counters themselves: the same participant hears an unsecured run at once.
    ChildProcess unsecured(RSMS_CLI_PATH, with({"run", "--duration", "2", "--quiet"}, bus("no-certificate")));
    const auto unsecured_result = unsecured.wait(25);
    EXPECT_EQ(unsecured_result.exit_code, 0) << unsecured_result.output;
    plain.participant()->set_listener(nullptr);
  }
  pai.signal(SIGTERM);
  const auto pai_result = pai.wait(15);
  const long long secured_samples = read_json_file(pai_json).at("samples_seen").get<long long>();
  std::remove(pai_json.c_str());
  EXPECT_GT(secured_samples, 100) << pai_result.output;
  EXPECT_EQ(secured_run_samples, 0);
  EXPECT_EQ(plain_matched, 0);
  // Discovery is encrypted: no writer or reader of the secured processes was revealed. The participant
  // announcement itself (SPDP: GUID, locators, identity token) is plaintext by the DDS Security specification.
  EXPECT_EQ(secured_writers, 0) << discovered.topics();
  EXPECT_EQ(secured_readers, 0) << discovered.topics();
  EXPECT_GT(discovered.writers.load(), 0) << "the unsecured run's writers were not discovered either";
  EXPECT_GT(plain_samples.load(), 50) << "the unsecured run was not heard either";
  std::printf(
      "unsecured participant: secured run %d writers, %d readers discovered, %d samples (secured rsms pai: "
      "%lld samples); unsecured run %d writers discovered, %d samples\n",
      secured_writers, secured_readers, secured_run_samples, secured_samples,
      discovered.writers.load() - secured_writers, plain_samples.load() - secured_run_samples);
}

TEST(SecureProcesses, AValidIdentityWithoutWritePermissionGetsNoBladeStateAccepted) {
  RSMS_VERIFIES("LLR-SEC-003", "HLR-SEC-001");
  const TestPki pki;
  // Its own (genuine) permissions: Fast DDS refuses the writer locally.
  {
    rsms::dds::DdsParticipant pai_identity(participant("no-write", "rsms-test-pai", pki.dir(), "pai"));
    EXPECT_THROW(rsms::dds::TypedWriter<rsms::BladeStatePubSubType>(pai_identity, rsms::dds::kBladeStateTopic),
                 rsms::dds::DdsError);
  }
  // Forged permissions (write everything) signed by a CA of its own: the writer exists, but the secured PAI
  // process checks the permissions against the real permissions CA and accepts none of its samples.
  const std::string rogue = pki.copy("rogue");
  TestPki::replace(rogue, "permissions_ca.cert.pem", pki.fixture("rogue_ca.cert.pem"));
  TestPki::replace(rogue, "governance.p7s", pki.fixture("forged_governance.p7s"));
  TestPki::replace(rogue, "pai.permissions.p7s", pki.fixture("forged_pai.permissions.p7s"));
  const std::string pai_json = "/tmp/rsms-sec-nowrite-" + std::to_string(getpid()) + ".json";
  ChildProcess pai(RSMS_CLI_PATH, with({"pai", "--secure", pki.dir(), "--duration", "25", "--json", pai_json},
                                       bus("no-write")));
  ASSERT_TRUE(pai.wait_for_output("rsms pai: listening", 10)) << pai.output_so_far();
  constexpr int kSamples = 100;
  int rogue_matched = 0;
  {
    rsms::dds::DdsParticipant forger(participant("no-write", "rsms-test-forger", rogue, "pai"));
    rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(forger, rsms::dds::kBladeStateTopic, 1000);
    std::this_thread::sleep_for(3s);  // discovery and the handshake that fails
    for (int i = 0; i < kSamples; ++i) {
      writer.write(blade_state(1000 + static_cast<std::uint64_t>(i)));
      rogue_matched = std::max(rogue_matched, writer.matched_readers());
      std::this_thread::sleep_for(10ms);
    }
  }
  // The control: the estimation identity, on the same bus, is heard.
  int good_matched = 0;
  {
    rsms::dds::DdsParticipant estimation(participant("no-write", "rsms-test-estimation", pki.dir(), "estimation"));
    rsms::dds::TypedWriter<rsms::BladeStatePubSubType> writer(estimation, rsms::dds::kBladeStateTopic, 10);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (writer.matched_readers() == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(50ms);
    }
    good_matched = writer.matched_readers();
    for (int i = 0; i < kSamples; ++i) {
      writer.write(blade_state(static_cast<std::uint64_t>(i)));
      std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(1s);  // acknowledgements
  }
  pai.signal(SIGTERM);
  const auto result = pai.wait(15);
  const std::string summary = read_text_file(pai_json);
  EXPECT_EQ(rogue_matched, 0);
  EXPECT_EQ(good_matched, 1);
  EXPECT_EQ(rsms::test::parse_json(summary, pai_json).at("samples_seen").get<long long>(), kSamples)
      << summary << result.output;
  std::remove(pai_json.c_str());
}

namespace {

// Every UDP payload sent on the loopback interface to the RTPS ports of one domain (7400 + 250 * domain + 0..249),
// read with an AF_PACKET socket (root only) on a thread of its own.
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain) : low_(7400 + 250 * domain), high_(low_ + 249) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd_ < 0) return;
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_IP);
    where.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    const timeval timeout{0, 100'000};
    const int buffer = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() { stop(); }
  bool open() const { return fd_ >= 0; }
  void stop() {
    stopping_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // Every payload, one after the other (read after stop()).
  const std::string& bytes() const { return bytes_; }
  int packets() const { return packets_; }

 private:
  void loop() {
    std::vector<unsigned char> b(65536);
    while (!stopping_) {
      const ssize_t n = ::recv(fd_, b.data(), b.size(), 0);
      if (n < 28 || (b[0] >> 4) != 4 || b[9] != IPPROTO_UDP) continue;
      const std::size_t ihl = static_cast<std::size_t>(b[0] & 0x0f) * 4;
      if (static_cast<std::size_t>(n) < ihl + 8) continue;
      const int port = (b[ihl + 2] << 8) | b[ihl + 3];
      if (port < low_ || port > high_) continue;
      bytes_.append(reinterpret_cast<const char*>(b.data() + ihl + 8), static_cast<std::size_t>(n) - ihl - 8);
      ++packets_;
    }
  }

  int low_, high_;
  int fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  std::string bytes_;
  int packets_ = 0;
};

struct CaptureResult {
  int samples = 0;       // BladeState the test's own reader received
  int in_plaintext = 0;  // of them, how many had an angle's 8 bytes (CDR, little-endian double) in the capture
  int packets = 0;
};

// `rsms run` (secured with `pki_dir`, or not) for a few seconds on its own partition, captured on loopback.
CaptureResult capture_run(const std::string& test, const std::string& pki_dir) {
  std::mutex mutex;
  std::vector<std::array<double, 3>> angles;
  LoopbackCapture capture(test_domain());
  if (!capture.open()) return {-1, -1, -1};
  {
    rsms::dds::DdsParticipant reader_participant(
        participant(test, "rsms-test-capture-reader", pki_dir, pki_dir.empty() ? "" : "recorder"));
    rsms::dds::TypedReader<rsms::BladeStatePubSubType> reader(
        reader_participant, rsms::dds::kBladeStateTopic,
        {[&](rsms::BladeState&& s) {
           const std::lock_guard lock(mutex);
           angles.push_back({s.lag_deg(), s.flap_deg(), s.pitch_deg()});
         },
         {}});
    std::vector<std::string> args{"run", "--duration", "4", "--quiet"};
    if (!pki_dir.empty()) args = with(args, {"--secure", pki_dir});
    ChildProcess run(RSMS_CLI_PATH, with(args, bus(test)));
    const auto result = run.wait(25);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  }
  capture.stop();
  CaptureResult r;
  r.samples = static_cast<int>(angles.size());
  r.packets = capture.packets();
  for (const auto& a : angles) {
    bool seen = false;
    for (const double angle : a) {
      char bytes[sizeof angle];
      std::memcpy(bytes, &angle, sizeof angle);
      seen = seen || capture.bytes().find(std::string(bytes, sizeof bytes)) != std::string::npos;
    }
    r.in_plaintext += seen ? 1 : 0;
  }
  return r;
}

}  // namespace

TEST(SecureProcesses, ALoopbackCaptureOfASecuredRunHoldsNoSampleInPlaintext) {
  RSMS_VERIFIES("LLR-SEC-004", "HLR-SEC-001");
  const TestPki pki;
  const TestPki payload_only(true);
  // The unsecured run first: the capture must see the angles' bytes, or it proves nothing (the loopback profile
  // carries data over UDP only; shared memory would bypass the capture).
  const CaptureResult plain = capture_run("capture-plain", "");
  if (plain.samples < 0) GTEST_SKIP() << "an AF_PACKET socket on lo needs root (CAP_NET_RAW)";
  const CaptureResult secured = capture_run("capture-secured", pki.dir());
  const CaptureResult payload = capture_run("capture-payload", payload_only.dir());
  std::printf(
      "loopback capture: unsecured run %d samples, %d with an angle in plaintext, %d packets; secured run %d "
      "samples, %d in plaintext, %d packets; payload-only governance %d samples, %d in plaintext, %d packets\n",
      plain.samples, plain.in_plaintext, plain.packets, secured.samples, secured.in_plaintext, secured.packets,
      payload.samples, payload.in_plaintext, payload.packets);
  EXPECT_GT(plain.samples, 50);
  EXPECT_GE(plain.in_plaintext, plain.samples * 9 / 10);
  EXPECT_GT(secured.samples, 50);
  EXPECT_GT(secured.packets, 100);
  EXPECT_EQ(secured.in_plaintext, 0);
  // The cheaper variant (docs/security.md) still hides every sample.
  EXPECT_GT(payload.samples, 50);
  EXPECT_EQ(payload.in_plaintext, 0);
}

TEST(SecureProcesses, BadSecurityFilesStopTheProcessBeforeFastDdsNamingTheFile) {
  RSMS_VERIFIES("LLR-SEC-005");
  const TestPki pki;
  auto estimation = [&](const std::string& dir) {
    return run_process(RSMS_CLI_PATH, with({"estimation", "--secure", dir, "--duration", "1"}, bus("bad-files")));
  };
  // A missing file: a command-line mistake (exit 2).
  const auto missing = estimation(pki.dir() + "/nowhere");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("--secure: no such file '" + pki.dir() + "/nowhere/identity_ca.cert.pem'"),
            std::string::npos)
      << missing.output;
  // Bad contents (exit 1), each named.
  struct Case {
    const char* name;
    const char* file;
    std::string source;
    const char* says;
  };
  const std::vector<Case> cases{
      {"expired", "estimation.cert.pem", pki.fixture("expired.cert.pem"), "expired on"},
      {"wrong-ca", "estimation.cert.pem", pki.fixture("wrong_ca.cert.pem"), "is not issued by the identity CA"},
      {"mismatch", "estimation.permissions.p7s", pki.file("pai.permissions.p7s"), "do not match the certificate"}};
  for (const auto& c : cases) {
    const auto dir = pki.copy(c.name);
    TestPki::replace(dir, c.file, c.source);
    const auto r = estimation(dir);
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(dir + "/" + c.file), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(r.output.find("SECURITY"), std::string::npos) << c.name << ": Fast DDS was reached: " << r.output;
  }
  // A replay may not pass for live data: the replay identity writes into replay* partitions only.
  const std::string recording = pki.file("governance.xml");  // any readable file: refused before it is opened
  const auto replay = run_process(RSMS_CLI_PATH, with({"replay", recording, "--secure", pki.dir()}, bus("bad-files")));
  EXPECT_EQ(replay.exit_code, 2) << replay.output;
  EXPECT_NE(replay.output.find("partitions named replay*"), std::string::npos) << replay.output;
}

TEST(SecureProcesses, TheRecorderRecordsASecuredRunAndTheReplayRepublishesItIntoReplayPartitionsOnly) {
  RSMS_VERIFIES("LLR-SEC-001", "LLR-SEC-003", "HLR-SEC-001");
  const TestPki pki;
  const std::string id = std::to_string(getpid());
  const std::string live = "/tmp/rsms-sec-live-" + id + ".sqlite";
  const std::string replayed = "/tmp/rsms-sec-replayed-" + id + ".sqlite";
  const std::string live_json = live + ".json", replayed_json = replayed + ".json";
  const auto record = [&](const std::string& out, const std::string& json, const std::string& partition_name) {
    return std::vector<std::string>{"record",      "--secure",    pki.dir(),        "--out",
                                    out,           "--force",     "--json", json,
                                    "--duration",  "25",          "--domain",       std::to_string(test_domain()),
                                    "--partition", partition_name};
  };
  {
    ChildProcess recorder(RSMS_CLI_PATH, record(live, live_json, partition("replay")));
    ASSERT_TRUE(recorder.wait_for_output("(secured as recorder)", 10)) << recorder.output_so_far();
    const auto run =
        run_process(RSMS_CLI_PATH, with({"run", "--secure", pki.dir(), "--duration", "3", "--quiet"}, bus("replay")));
    EXPECT_EQ(run.exit_code, 0) << run.output;
    std::this_thread::sleep_for(1s);
    recorder.signal(SIGTERM);
    const auto r = recorder.wait(15);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  const long long live_states = read_json_file(live_json).at("rows").at("BladeState").get<long long>();
  EXPECT_GT(live_states, 50) << read_text_file(live_json);
  {
    ChildProcess recorder(RSMS_CLI_PATH, record(replayed, replayed_json, "replay-" + partition("replay")));
    ASSERT_TRUE(recorder.wait_for_output("(secured as recorder)", 10)) << recorder.output_so_far();
    const auto replay = run_process(
        RSMS_CLI_PATH, {"replay", live, "--secure", pki.dir(), "--as-fast-as-possible", "--wait-for-readers", "1",
                        "--domain", std::to_string(test_domain()), "--partition", "replay-" + partition("replay")});
    EXPECT_EQ(replay.exit_code, 0) << replay.output;
    std::this_thread::sleep_for(1s);
    recorder.signal(SIGTERM);
    const auto r = recorder.wait(15);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(read_json_file(replayed_json).at("rows").at("BladeState").get<long long>(), live_states)
      << read_text_file(replayed_json);
  // Below the command line too: Access-Permissions refuses the replay identity a writer in a live partition.
  rsms::dds::DdsParticipant replay_identity(participant("replay", "rsms-test-replay", pki.dir(), "replay"));
  EXPECT_THROW(rsms::dds::TypedWriter<rsms::BladeStatePubSubType>(replay_identity, rsms::dds::kBladeStateTopic),
               rsms::dds::DdsError);
  // The replay's reader leaves SQLite's -wal and -shm files beside the recording it read.
  for (const auto& path :
       {live, replayed, live_json, replayed_json, live + "-wal", live + "-shm", replayed + "-wal", replayed + "-shm"}) {
    std::remove(path.c_str());
  }
}
