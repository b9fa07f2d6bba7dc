// rsms_e2e_latency: end-to-end latency of the RSMS host path beside Fast DDS's own one-way latency for the
// same message (issue 9, issue 6; HLR-PUB-001: host latency p99 <= 0.3 ms, within 3x of bare DDS).
//
// Path "rsms": per sample, the tool issues an external trigger to an AcquisitionComponent (as a hardware
// trigger generator would), then writes the encoded 8-blob camera-link frames (components/acquisition
// frame_codec) into the master sides of two real pseudo-terminals; the component reads the slave sides like
// RS-422 devices, decodes, pairs and publishes the StereoCentroids with the project's TypedWriter; a
// TypedReader receives it, in a second participant of this process (--mode same-process) or in a second
// process (--mode two-process: this program run again with --subscriber).
// Path "bare": a TypedWriter of the same topic, QoS and participant profile writes a StereoCentroids of the
// same content (8 + 8 blobs, complete) to the same kind of reader: Fast DDS's bare one-way latency.
// Path "rsms_blade_state" (issue 6): the same, with the virtual rig's projected disks in the frames (pattern C,
// at the trigger's nominal azimuth, --noise-px), and the acquisition handing each StereoCentroids to an
// EstimationComponent on a strand of the same io_context, as `rsms run` does; the reader takes BladeState.
// Path "bare_blade_state": a VALID BladeState written straight to a BladeState reader.
// Issue 6's metric = BladeState received - the time the acquisition read the frame's last byte. BladeState does
// not carry that time (only host_latency_ns, read -> written), so the publishing process keeps it by seq no
// from the StereoCentroids (frame_bytes_time_ns) and the parent pairs it with the reader's receive time.
//
// Latency = the reader's receive time (taken first thing in its handler) - the time just before the call
// that hands over the last byte (the write() of the later frame into its pty, or DataWriter::write()): so
// the syscall itself is counted, never missed. Both on CLOCK_MONOTONIC (std::chrono::steady_clock), which
// is one clock for every process of a Linux host.
//
// DDS: the project's profiles (rsms.participant.loopback: UDPv4 on 127.0.0.1 only, no shared memory), a
// domain of its own (default 60 + pid % 150) and a partition per path and run. Each path streams --warmup
// samples first (not counted), then --samples at --rate. Bounded: every wait has a timeout; the subscriber
// process ends itself after its deadline. Exit 0 if every measured sample of every path arrived and every
// measured BladeState is VALID, 1 if not, 2 on a usage error.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "components/acquisition/acquisition_component.hpp"
#include "components/acquisition/frame_codec.hpp"
#include "components/estimation/estimation_component.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/realtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "simulation/projected_blob_source.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/json/json.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using rsms::StereoCentroids;
using Writer = rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType>;

constexpr const char* kUsage =
    "usage: rsms_e2e_latency [--samples N] [--warmup N] [--rate HZ] [--mode same-process|two-process]\n"
    "                        [--domain D] [--noise-px SIGMA] [--secure DIR] [--realtime PRIO] [--json FILE]\n"
    "\n"
    "End-to-end latency of the RSMS host path (camera-link bytes written into two pseudo-terminals ->\n"
    "AcquisitionComponent -> StereoCentroids on the project's DDS writer -> a DDS reader) beside Fast DDS's\n"
    "bare one-way latency for the same message, same participant profile (UDPv4 loopback only); and the same\n"
    "with the estimation (virtual-rig disks -> EstimationComponent -> BladeState -> a DDS reader) beside bare\n"
    "Fast DDS for BladeState: issue 6's metric, frame bytes read -> BladeState delivered, p50/p99 and ratio.\n"
    "\n"
    "  --samples N   measured samples per path (default 2000, 10..1000000)\n"
    "  --warmup N    samples streamed first and not counted (default 100)\n"
    "  --rate HZ     samples per second (default 200, 1..20000)\n"
    "  --mode M      same-process: the reader is a second participant of this process;\n"
    "                two-process (default): the reader runs in a second process (this program, forked)\n"
    "  --domain D    DDS domain (default 60 + pid % 150)\n"
    "  --noise-px S  centroid noise of the virtual rig's cameras, 1-sigma px (default 0.05, 0..1)\n"
    "  --secure DIR  DDS Security with the files in DIR: the publisher as role run, the reader as recorder\n"
    "                (platform/dds/docs/security.md; make a test set with platform/dds/security/make_test_pki.sh)\n"
    "  --realtime P  run every thread of both processes at SCHED_FIFO priority P (1..99; root), as the airborne\n"
    "                processes do with `rsms run --realtime P`: on a loaded machine the tail is scheduling\n"
    "  --json FILE   also write the results as JSON\n"
    "Prints p50/p90/p99/max per path and the ratios of the RSMS p99 to the bare p99. Exit 0 when every measured\n"
    "sample of every path arrived and every BladeState is VALID, 1 otherwise, 2 on a usage error.\n";

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

void sleep_until_ns(std::int64_t t) {
  const timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Which topic a path's reader takes. The hidden --topic option of the subscriber process names it.
enum class TopicKind { kCentroids, kBladeState };
const char* topic_option(TopicKind t) { return t == TopicKind::kCentroids ? "centroids" : "blade-state"; }

struct Options {
  std::size_t samples = 2000;
  std::size_t warmup = 100;
  double rate_hz = 200.0;
  bool two_process = true;
  int domain = 60 + static_cast<int>(getpid() % 150);
  std::string json_file;
  // Hidden: the subscriber process.
  bool subscriber = false;
  std::string partition;
  double deadline_s = 60.0;
  TopicKind topic = TopicKind::kCentroids;
  double noise_px = 0.05;     // centroid noise of the virtual rig's cameras, 1-sigma px
  int realtime_priority = 0;  // SCHED_FIFO priority of every thread (0: the normal scheduler)
  std::string secure_dir;     // DDS Security files (platform/dds/docs/security.md); empty: unsecured
};

// The same blobs for both paths: eight disks per camera, as the throughput tool uses.
void fill_frame(std::uint64_t seq, std::uint8_t camera, rsms::acquisition::CameraFrame& f) {
  f.camera_id = camera;
  f.frame_counter = static_cast<std::uint32_t>(seq);
  f.trigger_index = static_cast<std::uint8_t>(seq % 7);
  f.flags = 0;
  f.blob_count = 8;
  for (int i = 0; i < 8; ++i) {
    f.blobs[i] = {100.0F + 40.0F * static_cast<float>(i % 4) + 0.01F * static_cast<float>(seq % 100),
                  200.0F + 40.0F * static_cast<float>(i / 4) + camera, 300.0F + static_cast<float>(i)};
  }
}

rsms::dds::ParticipantOptions participant_options(const Options& o, const std::string& partition, const char* name) {
  rsms::dds::ParticipantOptions p;
  p.domain_id = o.domain;
  p.partition = partition;
  p.name = name;
  if (!o.secure_dir.empty()) {  // DDS Security: the publisher holds rsms run's identity, the reader the recorder's
    p.security_dir = o.secure_dir;
    p.security_role = std::string(name) == "rsms-e2e-sub" ? "recorder" : "run";
  }
  return p;
}

// --- the receiving side ----------------------------------------------------------------------------------

// What the reader saw of one sample: when it arrived; for StereoCentroids also when the acquisition had read
// its last byte (StereoCentroids.frame_bytes_time_ns, the same clock), which splits the RSMS path at the link;
// for BladeState its status (the estimates must be VALID). 0 = none, status -1 = not a BladeState.
struct Arrival {
  std::int64_t received_ns = 0;
  std::int64_t bytes_read_ns = 0;
  int status = -1;
};

// What a reader keeps of a sample; false: the sample does not count (an incomplete StereoCentroids).
bool describe(const StereoCentroids& s, Arrival& a) {
  a.bytes_read_ns = s.frame_bytes_time_ns();
  return s.complete();
}
bool describe(const rsms::BladeState& s, Arrival& a) {
  a.status = static_cast<int>(s.status());
  return true;
}

class ReceiveLogBase {
 public:
  virtual ~ReceiveLogBase() = default;
  virtual bool matched() const = 0;
  virtual std::size_t received() const = 0;
  virtual std::vector<Arrival> times() const = 0;
};

// A reader that stamps each sample's arrival by its seq no.
template <typename PubSub>
class ReceiveLog : public ReceiveLogBase {
 public:
  using Sample = typename PubSub::type;
  ReceiveLog(const rsms::dds::ParticipantOptions& options, const rsms::dds::TopicSpec& topic, std::size_t total)
      : participant_(options),
        times_(total),
        bytes_read_(total),
        status_(total),
        reader_(participant_, topic, {[this](Sample&& s) { on_sample(s); }, {}}) {}

  bool matched() const override { return reader_.matched_writers() > 0; }
  std::size_t received() const override { return received_.load(std::memory_order_acquire); }
  std::vector<Arrival> times() const override {
    std::vector<Arrival> out(times_.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = {times_[i].load(std::memory_order_acquire), bytes_read_[i].load(std::memory_order_acquire),
                status_[i].load(std::memory_order_acquire)};
    }
    return out;
  }

 private:
  void on_sample(const Sample& s) {
    const std::int64_t t = now_ns();  // first: what follows is not the bus's time
    Arrival a;
    if (!describe(s, a) || s.seq_no() >= times_.size()) return;
    bytes_read_[s.seq_no()].store(a.bytes_read_ns, std::memory_order_release);
    status_[s.seq_no()].store(a.status, std::memory_order_release);
    std::int64_t expected = 0;
    if (times_[s.seq_no()].compare_exchange_strong(expected, t, std::memory_order_acq_rel)) {
      received_.fetch_add(1, std::memory_order_acq_rel);
    }
  }

  rsms::dds::DdsParticipant participant_;  // first: outlives the reader
  std::vector<std::atomic<std::int64_t>> times_;
  std::vector<std::atomic<std::int64_t>> bytes_read_;
  std::vector<std::atomic<int>> status_;
  std::atomic<std::size_t> received_{0};
  rsms::dds::TypedReader<PubSub> reader_;
};

std::unique_ptr<ReceiveLogBase> make_log(TopicKind topic, const rsms::dds::ParticipantOptions& options,
                                         std::size_t total) {
  if (topic == TopicKind::kBladeState) {
    return std::make_unique<ReceiveLog<rsms::BladeStatePubSubType>>(options, rsms::dds::kBladeStateTopic, total);
  }
  return std::make_unique<ReceiveLog<rsms::StereoCentroidsPubSubType>>(options, rsms::dds::kStereoCentroidsTopic,
                                                                       total);
}

// Where the reader lives: here or in a child process. wait_ready() says when the reader has matched the
// writer; collect() returns the receive times by seq no once all arrived or `grace` has passed.
class Receiver {
 public:
  virtual ~Receiver() = default;
  virtual bool wait_ready(std::chrono::milliseconds bound) = 0;
  virtual std::vector<Arrival> collect(std::size_t total, std::chrono::milliseconds grace) = 0;
};

class LocalReceiver : public Receiver {
 public:
  LocalReceiver(TopicKind topic, const rsms::dds::ParticipantOptions& options, std::size_t total)
      : log_(make_log(topic, options, total)) {}
  bool wait_ready(std::chrono::milliseconds bound) override {
    const auto end = Clock::now() + bound;
    while (!log_->matched() && Clock::now() < end) std::this_thread::sleep_for(5ms);
    return log_->matched();
  }
  std::vector<Arrival> collect(std::size_t total, std::chrono::milliseconds grace) override {
    const auto end = Clock::now() + grace;
    while (log_->received() < total && Clock::now() < end) std::this_thread::sleep_for(1ms);
    return log_->times();
  }

 private:
  std::unique_ptr<ReceiveLogBase> log_;
};

// This program again, with --subscriber: it prints READY when its reader has matched, then, when it has
// every sample or its stdin is closed, one line "R seq time_ns bytes_read_ns status" per sample received and END.
class ChildReceiver : public Receiver {
 public:
  ChildReceiver(const Options& o, TopicKind topic, const std::string& partition, std::size_t total) {
    char exe[4096] = {};
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) throw std::runtime_error(std::string("readlink /proc/self/exe: ") + std::strerror(errno));
    const double deadline_s = static_cast<double>(total) / o.rate_hz + 60.0;
    std::vector<std::string> args = {exe,
                                     "--subscriber",
                                     "--domain",
                                     std::to_string(o.domain),
                                     "--partition",
                                     partition,
                                     "--samples",
                                     std::to_string(total),
                                     "--deadline-s",
                                     std::to_string(deadline_s),
                                     "--topic",
                                     topic_option(topic)};
    if (!o.secure_dir.empty()) {
      args.emplace_back("--secure");
      args.push_back(o.secure_dir);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    }
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      ::dup2(in[0], 0);
      ::dup2(out[1], 1);
      ::execv(exe, argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    to_child_ = in[1];
    from_child_ = out[0];
  }
  ~ChildReceiver() override {
    close_stdin();
    if (from_child_ >= 0) ::close(from_child_);
    reap(5s);
  }

  bool wait_ready(std::chrono::milliseconds bound) override {
    const auto end = Clock::now() + bound;
    while (text_.find("READY\n") == std::string::npos && Clock::now() < end) {
      if (!read_some(end)) break;
    }
    return text_.find("READY\n") != std::string::npos;
  }

  std::vector<Arrival> collect(std::size_t total, std::chrono::milliseconds grace) override {
    // The child ends by itself when it has everything; after `grace` it is told to end (stdin closed).
    const auto tell = Clock::now() + grace;
    const auto end = tell + 10s;
    while (text_.find("END\n") == std::string::npos && Clock::now() < end) {
      if (Clock::now() >= tell) close_stdin();
      if (!read_some(std::min(end, Clock::now() + 50ms)) && child_exited_) break;
    }
    std::vector<Arrival> times(total);
    std::istringstream lines(text_);
    std::string line;
    while (std::getline(lines, line)) {  // anything else the child printed (Fast DDS logs) is skipped
      unsigned long long seq = 0;
      long long t = 0, read = 0;
      int status = -1;
      if (std::sscanf(line.c_str(), "R %llu %lld %lld %d", &seq, &t, &read, &status) == 4 && seq < total) {
        times[seq] = {t, read, status};
      }
    }
    close_stdin();
    reap(5s);
    return times;
  }

 private:
  // Reads what the child printed until `until`; false on EOF or timeout without data.
  bool read_some(Clock::time_point until) {
    if (from_child_ < 0) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    pollfd p{from_child_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::max<long long>(0, left))) <= 0) return false;
    char buf[65536];
    const ssize_t n = ::read(from_child_, buf, sizeof buf);
    if (n <= 0) {
      child_exited_ = true;
      return false;
    }
    text_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  void close_stdin() {
    if (to_child_ >= 0) ::close(to_child_);
    to_child_ = -1;
  }
  void reap(std::chrono::seconds bound) {
    if (pid_ <= 0) return;
    const auto end = Clock::now() + bound;
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() >= end) {
        ::kill(pid_, SIGKILL);  // our own child only, by its pid
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(10ms);
    }
    pid_ = -1;
  }

  pid_t pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  bool child_exited_ = false;
  std::string text_;
};

int run_subscriber(const Options& o) {
  const std::unique_ptr<ReceiveLogBase> log_owner =
      make_log(o.topic, participant_options(o, o.partition, "rsms-e2e-sub"), o.samples);
  ReceiveLogBase& log = *log_owner;
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.deadline_s);
  bool ready = false;
  bool stdin_open = true;
  while (Clock::now() < deadline && log.received() < o.samples && stdin_open) {
    if (!ready && log.matched()) {
      std::fputs("READY\n", stdout);
      std::fflush(stdout);
      ready = true;
    }
    pollfd p{0, POLLIN, 0};
    if (::poll(&p, 1, 5) > 0) {
      char buf[256];
      if (::read(0, buf, sizeof buf) <= 0) stdin_open = false;  // EOF: the parent says stop
    }
  }
  const std::vector<Arrival> times = log.times();
  std::string out;
  out.reserve(times.size() * 32);
  char line[96];
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i].received_ns == 0) continue;
    std::snprintf(line, sizeof line, "R %zu %lld %lld %d\n", i, static_cast<long long>(times[i].received_ns),
                  static_cast<long long>(times[i].bytes_read_ns), times[i].status);
    out += line;
  }
  out += "END\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::fflush(stdout);
  return 0;
}

std::unique_ptr<Receiver> make_receiver(const Options& o, TopicKind topic, const std::string& partition,
                                        std::size_t total) {
  if (o.two_process) return std::make_unique<ChildReceiver>(o, topic, partition, total);
  return std::make_unique<LocalReceiver>(topic, participant_options(o, partition, "rsms-e2e-sub"), total);
}

// --- the two paths -------------------------------------------------------------------------------------------

struct PathResult {
  std::string name;
  std::string description;
  std::size_t measured = 0;
  std::vector<std::int64_t> latency_ns;  // of the measured samples received
  // RSMS paths, split at the link: last byte handed over -> read by the acquisition; read -> reader.
  std::vector<std::int64_t> link_ns, after_read_ns;
  long long valid = -1;                  // BladeState paths: measured samples received with status VALID; -1 otherwise
  std::array<long long, 5> by_status{};  // BladeState paths: received by status (VALID .. MISSING)
  // BladeState path, per camera (left, right), from the acquisition's assembler over the whole run (warm-up
  // included): samples closed without that camera's frame, and frames that came after their sample's deadline.
  // Every frame is written, so each frame that missed its sample must have come late; one that never came was lost
  // by the chain itself, which a MISSING record must not hide.
  std::array<std::uint64_t, 2> frames_never_arrived{}, frames_late{};
  std::string error;  // set if the path could not run
};

// A pseudo-terminal in raw mode; the acquisition opens the slave by name like an RS-422 device.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string slave_name;
  Pty() {
    char name[256] = {};
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
      throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
    }
    termios t{};
    ::tcgetattr(slave, &t);
    ::cfmakeraw(&t);  // before anyone reads: no echo or translation
    ::tcsetattr(slave, TCSANOW, &t);
    ::fcntl(master, F_SETFD, FD_CLOEXEC);
    ::fcntl(slave, F_SETFD, FD_CLOEXEC);
    slave_name = name;
  }
  ~Pty() {
    ::close(master);
    ::close(slave);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  bool write_all(const std::byte* data, std::size_t n) const {
    while (n > 0) {
      const ssize_t w = ::write(master, data, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return false;
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }
};

// Paces `total` samples at the rate; `send(seq)` returns the time stamped for that sample (0 if it failed).
template <typename Send>
std::vector<std::int64_t> stream(const Options& o, std::size_t total, Send send) {
  std::vector<std::int64_t> sent(total, 0);
  const auto period = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::int64_t t0 = now_ns() + 1'000'000;
  for (std::size_t seq = 0; seq < total; ++seq) {
    sleep_until_ns(t0 + static_cast<std::int64_t>(seq) * period);
    sent[seq] = send(seq);
  }
  return sent;
}

// `bytes_read_ns` (by seq no): when the acquisition read each sample's last byte, kept in the publishing
// process (BladeState does not carry it); empty: take it from the reader's Arrival (StereoCentroids does).
void latencies(PathResult& r, const Options& o, const std::vector<std::int64_t>& sent,
               const std::vector<Arrival>& received, bool split, const std::vector<std::int64_t>& bytes_read_ns = {}) {
  r.measured = o.samples;
  bool states = false;  // the reader took BladeState: count the VALID ones
  long long valid = 0;
  for (std::size_t seq = o.warmup; seq < sent.size(); ++seq) {
    const Arrival& a = received[seq];
    if (sent[seq] == 0 || a.received_ns == 0) continue;
    r.latency_ns.push_back(a.received_ns - sent[seq]);
    states = states || a.status >= 0;
    if (a.status == static_cast<int>(rsms::sample_status::VALID)) ++valid;
    if (a.status >= 0 && a.status < 5) ++r.by_status[static_cast<std::size_t>(a.status)];
    if (split) {
      const std::int64_t read = bytes_read_ns.empty() ? a.bytes_read_ns : bytes_read_ns[seq];
      r.link_ns.push_back(read - sent[seq]);
      r.after_read_ns.push_back(a.received_ns - read);
    }
  }
  r.valid = states ? valid : -1;
}

// Path "rsms" (estimate = false): the StereoCentroids the acquisition publishes, to the reader.
// Path "rsms_blade_state" (estimate = true): the frames carry the virtual rig's projected disks at the rotor's
// azimuth, the acquisition hands each StereoCentroids to an EstimationComponent on a strand of the same
// io_context (as `rsms run` does; the StereoCentroids also goes on the bus, as there), and the reader takes the
// BladeState. BladeState has no frame_bytes_time_ns: the publisher keeps it by seq no from the StereoCentroids.
PathResult run_rsms_path(const Options& o, bool estimate) {
  PathResult r;
  r.name = estimate ? "rsms_blade_state" : "rsms";
  r.description = estimate ? "virtual-rig camera-link frames written into two ptys -> AcquisitionComponent (decode, "
                             "pair) -> EstimationComponent (match, triangulate, attitude, sigma) -> BladeState on "
                             "its TypedWriter -> TypedReader"
                           : "camera-link frames written into two ptys -> AcquisitionComponent (decode, pair) -> "
                             "StereoCentroids on TypedWriter -> TypedReader";
  const std::size_t total = o.warmup + o.samples;
  const std::string partition = "rsms-e2e-" + std::to_string(getpid()) + "-" + r.name;
  std::unique_ptr<Receiver> receiver = make_receiver(o, estimate ? TopicKind::kBladeState : TopicKind::kCentroids,
                                                     partition, total);  // forks before threads start
  rsms::dds::DdsParticipant participant(participant_options(o, partition, "rsms-e2e-pub"));
  Writer writer(participant, rsms::dds::kStereoCentroidsTopic);
  std::array<Pty, 2> ptys;

  boost::asio::io_context io;
  const auto rig = rsms::simulation::default_virtual_installation();
  const auto target = rsms::simulation::target_for(rig, rsms::estimation::Pattern::C);
  const rsms::simulation::RotorSpeedProfile rotor(293.0);
  const std::chrono::nanoseconds rotor_t0(now_ns());
  const rsms::simulation::ProjectedBlobSource blobs(rig, rsms::estimation::Pattern::C, rsms::simulation::BladeMotion{},
                                                    rotor, rotor_t0, o.noise_px, 1);
  std::optional<rsms::estimation::EstimationComponent> estimation;
  std::atomic<std::size_t> states{0};
  if (estimate) {
    estimation.emplace(boost::asio::make_strand(io), participant,
                       rsms::estimation::EstimationStage(rsms::estimation::SampleEstimator(rig.stereo, target), 7),
                       rsms::estimation::EstimationRole::kPrimary,
                       rsms::estimation::EstimationComponent::Observers{
                           [&](const rsms::BladeState&) { states.fetch_add(1, std::memory_order_release); }, {}});
  }
  std::vector<std::atomic<std::int64_t>> bytes_read(total);
  rsms::acquisition::AcquisitionConfig ac;
  ac.serial_devices = {ptys[0].slave_name, ptys[1].slave_name};
  ac.trigger_source = rsms::acquisition::TriggerSource::kExternal;
  std::atomic<int> links_open{0};
  std::atomic<std::size_t> published{0}, refused{0};
  auto acq = std::make_unique<rsms::acquisition::AcquisitionComponent>(
      io, ac,
      [&](const StereoCentroids& s) {
        if (!writer.write(s)) refused.fetch_add(1);
        if (estimation) {
          if (s.seq_no() < total) bytes_read[s.seq_no()].store(s.frame_bytes_time_ns(), std::memory_order_release);
          estimation->post(s);
        }
        published.fetch_add(1, std::memory_order_release);
      },
      rsms::acquisition::AcquisitionComponent::TriggerOutput{},
      [&](int, rsms::platform::LinkState state, const std::string&) {
        if (state == rsms::platform::LinkState::kOpen) links_open.fetch_add(1);
      });
  auto guard = boost::asio::make_work_guard(io);
  acq->start();
  std::thread acquisition_thread([&] { io.run(); });

  const auto ready_by = Clock::now() + 10s;
  while (links_open.load() < 2 && Clock::now() < ready_by) std::this_thread::sleep_for(5ms);
  const bool links_ok = links_open.load() >= 2;
  bool ready = links_ok && receiver->wait_ready(10s);
  // The reader's match says a writer of its topic was discovered; the path's own writer must see the reader too.
  while (ready && !estimate && writer.matched_readers() < 1 && Clock::now() < ready_by) {
    std::this_thread::sleep_for(5ms);
  }
  ready = ready && (estimate || writer.matched_readers() >= 1);
  // The estimation's BladeState writer is the component's own: the reader has matched it (one way of the
  // discovery); the writer's side of the same exchange follows within milliseconds. The warm-up covers the rest.
  if (ready && estimate) std::this_thread::sleep_for(300ms);

  if (ready) {
    rsms::acquisition::CameraFrame left, right;
    std::byte left_bytes[rsms::acquisition::kMaxFrameBytes], right_bytes[rsms::acquisition::kMaxFrameBytes];
    const std::vector<std::int64_t> sent = stream(o, total, [&](std::size_t seq) -> std::int64_t {
      rsms::acquisition::Trigger t;
      t.seq_no = seq;
      t.revolution = static_cast<std::uint32_t>(seq / 7);
      t.k = static_cast<std::uint16_t>(seq % 7);
      t.azimuth_deg = 360.0 * t.k / 7.0;
      t.time = std::chrono::nanoseconds(now_ns());
      fill_frame(seq, 0, left);
      fill_frame(seq, 1, right);
      if (estimate) {  // the disks the cameras see at the trigger's nominal azimuth (8 per camera), as in rsms run
        rsms::acquisition::Trigger at_azimuth = t;
        at_azimuth.time = rotor_t0 + rotor.time_at_azimuth(2.0 * std::numbers::pi * static_cast<double>(seq) / 7.0);
        blobs(at_azimuth, 0, left);
        blobs(at_azimuth, 1, right);
      }
      const std::size_t nl = rsms::acquisition::encode_frame(left, left_bytes);
      const std::size_t nr = rsms::acquisition::encode_frame(right, right_bytes);
      acq->on_external_trigger(t);  // posted before the bytes exist: the sample is open first
      if (!ptys[0].write_all(left_bytes, nl)) return 0;
      const std::int64_t stamp = now_ns();  // just before the last byte is handed over
      return ptys[1].write_all(right_bytes, nr) ? stamp : 0;
    });
    const auto drained_by = Clock::now() + 2s;
    while ((published.load(std::memory_order_acquire) < total ||
            (estimate && states.load(std::memory_order_acquire) < total)) &&
           Clock::now() < drained_by) {
      std::this_thread::sleep_for(1ms);
    }
    std::vector<std::int64_t> read_times;
    if (estimate) {
      read_times.resize(total);
      for (std::size_t i = 0; i < total; ++i) read_times[i] = bytes_read[i].load(std::memory_order_acquire);
    }
    latencies(r, o, sent, receiver->collect(total, 2s), true, read_times);
    if (refused.load() != 0) r.error = std::to_string(refused.load()) + " samples refused by the DDS writer";
  } else {
    r.measured = o.samples;
    r.error = links_ok ? "the DDS reader and writer did not match within 10 s" : "the pty links did not open";
    receiver->collect(total, 0ms);
  }

  // A frame that missed its deadline is still on its way when the last record is out: time to read it, so that
  // it is counted late rather than lost.
  if (estimate && ready) std::this_thread::sleep_for(200ms);
  std::atomic<bool> stopped{false};
  acq->stop_triggers();
  acq->stop([&] { stopped.store(true); });
  const auto stop_by = Clock::now() + 5s;
  while (!stopped.load() && Clock::now() < stop_by) std::this_thread::sleep_for(1ms);
  guard.reset();
  io.stop();
  acquisition_thread.join();
  if (estimate) {  // the io_context has stopped: the component's counters are read from no other thread now
    const auto counters = acq->counters();
    for (std::size_t cam = 0; cam < 2; ++cam) {
      r.frames_never_arrived[cam] = counters.camera[cam].assembler.never_arrived;
      r.frames_late[cam] = counters.camera[cam].assembler.late;
    }
  }
  acq.reset();
  estimation.reset();
  receiver.reset();
  return r;
}

// Waits until the path's reader and writer have matched both ways.
template <typename W>
bool wait_matched(Receiver& receiver, W& writer) {
  const auto ready_by = Clock::now() + 10s;
  bool ready = receiver.wait_ready(10s);
  while (ready && writer.matched_readers() < 1 && Clock::now() < ready_by) std::this_thread::sleep_for(5ms);
  return ready && writer.matched_readers() >= 1;
}

// What the acquisition publishes for a complete trigger, field for field.
void fill_centroids(std::size_t seq, StereoCentroids& m) {
  rsms::acquisition::CameraFrame frame;
  m.seq_no(seq);
  m.revolution(static_cast<std::uint32_t>(seq / 7));
  m.k(static_cast<std::uint16_t>(seq % 7));
  m.triggers_per_rev(7);
  m.azimuth_deg(360.0 * m.k() / 7.0);
  m.complete(true);
  for (std::uint8_t cam = 0; cam < 2; ++cam) {
    fill_frame(seq, cam, frame);
    rsms::CameraCentroids& c = cam == 0 ? m.left() : m.right();
    c.received(true);
    c.frame_counter(frame.frame_counter);
    c.frame_flags(frame.flags);
    c.blobs().resize(frame.blob_count);
    for (std::size_t b = 0; b < frame.blob_count; ++b) {
      c.blobs()[b].x_px(frame.blobs[b].x_px);
      c.blobs()[b].y_px(frame.blobs[b].y_px);
      c.blobs()[b].area_px(frame.blobs[b].area_px);
    }
  }
}

// What the estimation publishes for a VALID sample: same fields set, empty reason (the same size on the wire).
void fill_state(std::size_t seq, rsms::BladeState& m) {
  m.blade_id(0);
  m.seq_no(seq);
  m.revolution(static_cast<std::uint32_t>(seq / 7));
  m.k(static_cast<std::uint16_t>(seq % 7));
  m.azimuth_deg(360.0 * m.k() / 7.0);
  m.lag_deg(-2.0);
  m.flap_deg(4.0 + 0.001 * static_cast<double>(seq % 100));
  m.pitch_deg(10.0);
  m.t_mm({0.4, 0.0, 0.1});
  m.sigma_lag_deg(0.01);
  m.sigma_flap_deg(0.01);
  m.sigma_pitch_deg(0.02);
  m.status(rsms::sample_status::VALID);
  m.disks_used(8);
  m.dropped_disk(' ');
  m.residual_mm(0.02);
}

// Fast DDS bare one-way: the path's message written by a TypedWriter of the same topic, QoS and participant
// profile straight to the same kind of reader.
template <typename PubSub, typename Fill>
PathResult run_bare_path(const Options& o, const std::string& name, const std::string& description, TopicKind topic,
                         const rsms::dds::TopicSpec& spec, Fill fill) {
  PathResult r;
  r.name = name;
  r.description = description;
  const std::size_t total = o.warmup + o.samples;
  const std::string partition = "rsms-e2e-" + std::to_string(getpid()) + "-" + name;
  std::unique_ptr<Receiver> receiver = make_receiver(o, topic, partition, total);
  rsms::dds::DdsParticipant participant(participant_options(o, partition, "rsms-e2e-pub"));
  rsms::dds::TypedWriter<PubSub> writer(participant, spec);
  if (!wait_matched(*receiver, writer)) {
    r.measured = o.samples;
    r.error = "the DDS reader and writer did not match within 10 s";
    receiver->collect(total, 0ms);
    return r;
  }
  typename PubSub::type m;
  std::size_t refused = 0;
  const std::vector<std::int64_t> sent = stream(o, total, [&](std::size_t seq) -> std::int64_t {
    fill(seq, m);
    const std::int64_t stamp = now_ns();
    m.trigger_time_ns(stamp);
    if constexpr (std::is_same_v<PubSub, rsms::StereoCentroidsPubSubType>) m.frame_bytes_time_ns(stamp);
    if (!writer.write(m)) {
      ++refused;
      return 0;
    }
    return stamp;
  });
  latencies(r, o, sent, receiver->collect(total, 2s), false);
  if (refused != 0) r.error = std::to_string(refused) + " samples refused by the DDS writer";
  return r;
}

// --- report ----------------------------------------------------------------------------------------------

struct Stats {
  std::int64_t min = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
  double mean = 0.0;
};

Stats stats_of(std::vector<std::int64_t> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double p) {  // nearest rank
    const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::min(v.size(), std::max<std::size_t>(1, i)) - 1];
  };
  s.min = v.front();
  s.p50 = rank(0.50);
  s.p90 = rank(0.90);
  s.p99 = rank(0.99);
  s.max = v.back();
  double sum = 0.0;
  for (const auto x : v) sum += static_cast<double>(x);
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

rsms::json::Json path_json(const PathResult& r, const Stats& s) {
  rsms::json::Json o{{"description", r.description},
                     {"measured", r.measured},
                     {"received", r.latency_ns.size()},
                     {"lost", r.measured - r.latency_ns.size()},
                     {"min_ns", s.min},
                     {"p50_ns", s.p50},
                     {"p90_ns", s.p90},
                     {"p99_ns", s.p99},
                     {"max_ns", s.max},
                     {"mean_ns", s.mean}};
  if (!r.link_ns.empty()) {
    const Stats link = stats_of(r.link_ns), after = stats_of(r.after_read_ns);
    o["link_p50_ns"] = link.p50;
    o["link_p99_ns"] = link.p99;
    o["read_to_reader_p50_ns"] = after.p50;
    o["read_to_reader_p99_ns"] = after.p99;
  }
  if (r.valid >= 0) {
    o["valid"] = r.valid;
    o["missing"] = r.by_status[4];
    o["frames_never_arrived"] = {r.frames_never_arrived[0], r.frames_never_arrived[1]};
    o["frames_late"] = {r.frames_late[0], r.frames_late[1]};
  }
  o["error"] = r.error;
  return o;
}

std::optional<Options> parse(int argc, char** argv, std::string& error) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--subscriber") {
      o.subscriber = true;
      continue;
    }
    if (i + 1 >= argc) {
      error = "option " + a + " needs a value (or is unknown)";
      return std::nullopt;
    }
    const std::string v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    const bool numeric = end != v.c_str() && *end == '\0' && std::isfinite(x);
    auto bad = [&](const char* bound) {
      error = a;
      error.append(" ").append(v).append(": must be ").append(bound);
      return std::nullopt;
    };
    if (a == "--samples") {
      if (!numeric || x < 10 || x > 1e6) return bad("10..1000000");
      o.samples = static_cast<std::size_t>(x);
    } else if (a == "--warmup") {
      if (!numeric || x < 0 || x > 1e5) return bad("0..100000");
      o.warmup = static_cast<std::size_t>(x);
    } else if (a == "--rate") {
      if (!numeric || x < 1 || x > 20000) return bad("1..20000 Hz");
      o.rate_hz = x;
    } else if (a == "--domain") {
      if (!numeric || x < 0 || x > 232) return bad("0..232");
      o.domain = static_cast<int>(x);
    } else if (a == "--mode") {
      if (v != "same-process" && v != "two-process") return bad("same-process or two-process");
      o.two_process = v == "two-process";
    } else if (a == "--json") {
      o.json_file = v;
    } else if (a == "--partition") {
      o.partition = v;
    } else if (a == "--secure") {
      o.secure_dir = v;
    } else if (a == "--realtime") {
      if (!numeric || x < 1 || x > 99) return bad("1..99");
      o.realtime_priority = static_cast<int>(x);
    } else if (a == "--noise-px") {
      if (!numeric || x < 0 || x > 1) return bad("0..1 px");
      o.noise_px = x;
    } else if (a == "--topic") {
      if (v != "centroids" && v != "blade-state") return bad("centroids or blade-state");
      o.topic = v == "centroids" ? TopicKind::kCentroids : TopicKind::kBladeState;
    } else if (a == "--deadline-s") {
      if (!numeric || x <= 0) return bad("> 0");
      o.deadline_s = x;
    } else {
      error = "unknown option " + a;
      return std::nullopt;
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  std::string error;
  const std::optional<Options> parsed = parse(argc, argv, error);
  if (!parsed) {
    std::fprintf(stderr, "rsms_e2e_latency: %s\n%s", error.c_str(), kUsage);
    return 2;
  }
  const Options& o = *parsed;
  ::signal(SIGPIPE, SIG_IGN);  // a subscriber that died must not kill us mid-write
  try {
    // Before any participant or thread exists: they, and the forked subscriber, inherit the policy.
    if (o.realtime_priority > 0) rsms::platform::run_realtime(o.realtime_priority);
    if (o.subscriber) return run_subscriber(o);

    const PathResult rsms_path = run_rsms_path(o, false);
    const PathResult bare_path = run_bare_path<rsms::StereoCentroidsPubSubType>(
        o, "fastdds_bare",
        "the same StereoCentroids (8 + 8 blobs) written by a "
        "TypedWriter straight to the TypedReader",
        TopicKind::kCentroids, rsms::dds::kStereoCentroidsTopic, fill_centroids);
    const PathResult blade_path = run_rsms_path(o, true);
    const PathResult bare_blade_path = run_bare_path<rsms::BladeStatePubSubType>(
        o, "fastdds_bare_blade_state",
        "a VALID BladeState (the estimation's message, same size) written by a TypedWriter of rsms/BladeState "
        "straight to the TypedReader",
        TopicKind::kBladeState, rsms::dds::kBladeStateTopic, fill_state);
    const Stats rs = stats_of(rsms_path.latency_ns), bs = stats_of(bare_path.latency_ns);
    const Stats ls = stats_of(blade_path.latency_ns), lbs = stats_of(bare_blade_path.latency_ns);
    // Issue 6's metric: frame bytes read by the acquisition -> BladeState in the subscriber.
    const Stats issue = stats_of(blade_path.after_read_ns);
    auto ratio = [](std::int64_t a, std::int64_t b) {
      return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
    };
    const double ratio_p99 = ratio(rs.p99, bs.p99), ratio_p50 = ratio(rs.p50, bs.p50);
    const double issue_ratio_p99 = ratio(issue.p99, lbs.p99), issue_ratio_p50 = ratio(issue.p50, lbs.p50);
    const char* mode = o.two_process ? "two-process" : "same-process";

    std::printf(
        "rsms_e2e_latency: %s, %zu samples (+%zu warm-up) per path at %.0f Hz, domain %d, UDPv4 loopback "
        "(rsms.participant.loopback)%s%s; rsms::StereoCentroids 8 + 8 blobs, rsms::BladeState\n",
        mode, o.samples, o.warmup, o.rate_hz, o.domain, o.secure_dir.empty() ? "" : ", DDS Security (encrypted)",
        o.realtime_priority > 0 ? (", SCHED_FIFO " + std::to_string(o.realtime_priority)).c_str() : "");
    std::printf("%-50s %11s %9s %9s %9s %9s\n", "path (latency in us)", "received", "p50", "p90", "p99", "max");
    const std::array<std::pair<const PathResult*, const char*>, 4> rows{{
        {&rsms_path, "RSMS pty bytes -> StereoCentroids reader"},
        {&bare_path, "Fast DDS bare one-way, StereoCentroids"},
        {&blade_path, "RSMS pty bytes -> BladeState reader"},
        {&bare_blade_path, "Fast DDS bare one-way, BladeState"},
    }};
    for (const auto& [p, label] : rows) {
      const Stats s = stats_of(p->latency_ns);
      std::printf("%-50s %5zu/%-5zu %9.1f %9.1f %9.1f %9.1f%s%s\n", label, p->latency_ns.size(), p->measured,
                  static_cast<double>(s.p50) * 1e-3, static_cast<double>(s.p90) * 1e-3,
                  static_cast<double>(s.p99) * 1e-3, static_cast<double>(s.max) * 1e-3, p->error.empty() ? "" : "  ",
                  p->error.c_str());
    }
    for (const auto* p : {&rsms_path, &blade_path}) {
      if (p->link_ns.empty()) continue;
      const Stats link = stats_of(p->link_ns), after = stats_of(p->after_read_ns);
      std::printf(
          "  %s split at the link: bytes handed to the pty -> read by the acquisition p50 %.1f p99 %.1f; "
          "read -> reader p50 %.1f p99 %.1f\n",
          p == &rsms_path ? "StereoCentroids" : "BladeState", static_cast<double>(link.p50) * 1e-3,
          static_cast<double>(link.p99) * 1e-3, static_cast<double>(after.p50) * 1e-3,
          static_cast<double>(after.p99) * 1e-3);
    }
    if (blade_path.valid >= 0) {
      const auto& n = blade_path.by_status;
      std::printf(
          "  BladeState estimates VALID: %lld of %zu received (RECOVERED %lld, DEGRADED %lld, INVALID %lld, "
          "MISSING %lld)\n",
          blade_path.valid, blade_path.latency_ns.size(), n[1], n[2], n[3], n[4]);
    }
    std::printf("ratio RSMS / bare (StereoCentroids, from the pty write): p50 %.2f, p99 %.2f\n", ratio_p50, ratio_p99);
    std::printf(
        "issue 6: frame bytes read -> BladeState in the %s: p50 %.1f us, p99 %.1f us; Fast DDS bare BladeState "
        "p99 %.1f us; ratio p99 %.2f (targets: p99 <= 300 us, ratio <= 3): %s\n",
        o.two_process ? "other process" : "same process (another participant)", static_cast<double>(issue.p50) * 1e-3,
        static_cast<double>(issue.p99) * 1e-3, static_cast<double>(lbs.p99) * 1e-3, issue_ratio_p99,
        issue.p99 > 0 && issue.p99 <= 300'000 && issue_ratio_p99 <= 3.0 ? "met" : "not met");

    if (!o.json_file.empty()) {
      using rsms::json::Json;
      const Json report{
          {"tool", "rsms_e2e_latency"},
          {"mode", mode},
          {"samples", o.samples},
          {"warmup", o.warmup},
          {"rate_hz", o.rate_hz},
          {"domain", o.domain},
          {"secure", !o.secure_dir.empty()},
          {"realtime_priority", o.realtime_priority},
          {"message", "rsms::StereoCentroids, 8 blobs per camera; rsms::BladeState"},
          {"transport", "UDPv4 on 127.0.0.1 (rsms.participant.loopback, no shared memory)"},
          {"clock", "CLOCK_MONOTONIC"},
          {"paths", Json{{"rsms", path_json(rsms_path, rs)},
                         {"fastdds_bare", path_json(bare_path, bs)},
                         {"rsms_blade_state", path_json(blade_path, ls)},
                         {"fastdds_bare_blade_state", path_json(bare_blade_path, lbs)}}},
          {"ratio_p50", ratio_p50},
          {"ratio_p99", ratio_p99},
          {"issue6", Json{{"definition",
                           "frame bytes read by the acquisition -> BladeState delivered to the reader, vs Fast DDS "
                           "bare one-way BladeState"},
                          {"p50_ns", issue.p50},
                          {"p99_ns", issue.p99},
                          {"bare_p50_ns", lbs.p50},
                          {"bare_p99_ns", lbs.p99},
                          {"ratio_p50", issue_ratio_p50},
                          {"ratio_p99", issue_ratio_p99}}}};
      std::ofstream f(o.json_file);
      f << rsms::json::to_text(report, 1) << "\n";
      if (!f) {
        std::fprintf(stderr, "rsms_e2e_latency: cannot write %s\n", o.json_file.c_str());
        return 1;
      }
    }
    bool ok = true;
    for (const auto& [p, label] : rows) ok = ok && p->error.empty() && p->latency_ns.size() == p->measured;
    // On the virtual rig every estimate is VALID, or MISSING when a frame came too late on a loaded host (flagged
    // as such, never a wrong number); anything else is a fault of the chain.
    ok = ok && blade_path.valid + blade_path.by_status[4] == static_cast<long long>(blade_path.measured);
    // A MISSING record is "too late" only when its frames did come, after the deadline: a frame that never came was
    // lost by the chain.
    for (std::size_t cam = 0; cam < 2; ++cam) {
      if (blade_path.frames_late[cam] != blade_path.frames_never_arrived[cam]) {
        std::fprintf(stderr, "rsms_e2e_latency: %s camera: %llu samples closed without its frame, %llu frames late\n",
                     cam == 0 ? "left" : "right", static_cast<unsigned long long>(blade_path.frames_never_arrived[cam]),
                     static_cast<unsigned long long>(blade_path.frames_late[cam]));
        ok = false;
      }
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rsms_e2e_latency: %s\n", e.what());
    return 1;
  }
}
