#pragma once
// AcquisitionComponent: the Asio shell of the acquisition chain (docs/acquisition-component.md). It owns a
// strand of the process's io_context, the two camera links (serial ttys, or UDP), one FrameDecoder per link,
// the TriggerGenerator and the StereoAssembler, and moves data between them and the world:
//
//   1/rev pulse times --on_pulse()--> TriggerGenerator --steady_timer at next_event_time()--> Trigger
//       (or, with an external trigger source, on_external_trigger(Trigger))
//       --> StereoAssembler::on_trigger, then the trigger output (the wire to the cameras and the strobe)
//   link bytes --> FrameDecoder (per camera) --> camera id checked against the link --> on_frame(now)
//   StereoAssembler (advance() by a steady_timer at next_deadline()) --> StereoSample
//       --> rsms::StereoCentroids (idl/StereoCentroids.idl) --> the sample sink
//
// Every trigger ends as exactly one StereoCentroids, complete or not (reason in the message); stop() closes
// the links and the assembler so that open triggers still end as one record each (LLR-ACQ-018..021).
//
// Threading: every member function may be called from any thread; the work is posted to the component's
// strand. The callbacks (trigger output, sample sink, state events) run on that strand; they must not
// block. Times are nanoseconds on the host's steady clock (std::chrono::steady_clock::time_since_epoch()),
// the clock of StereoCentroids.trigger_time_ns and frame_bytes_time_ns.
//
// Lifetime: call stop() and let the io_context run until the completion handler has been called before
// destroying the component (as for the links it owns).
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/stereo_assembler.hpp"
#include "components/acquisition/trigger_generator.hpp"
#include "platform/links/link_types.hpp"
#include "platform/links/serial_link.hpp"
#include "platform/links/udp_link.hpp"
#include "rsms_idl/StereoCentroids.h"

namespace rsms::acquisition {

enum class CameraLinkKind { kSerial, kUdp };

// Where the triggers come from.
//  - kPulses: the 1/rev pulses given to on_pulse() drive the component's TriggerGenerator (paper §4.2).
//  - kExternal: an external trigger source issues them and hands each one, with its identity, to
//    on_external_trigger(): a hardware trigger generator that strobes the cameras itself, a replayed trigger
//    log, or a test rig. The generator is not used and pulses are ignored (counted).
enum class TriggerSource { kPulses, kExternal };

struct AcquisitionConfig {
  CameraLinkKind link = CameraLinkKind::kSerial;
  // Serial: one tty per camera ([0] left, [1] right), e.g. /dev/ttyRS422-0 or a pty symlink.
  std::array<std::string, 2> serial_devices;
  unsigned baud_rate = 115200;
  std::chrono::milliseconds reopen_interval{200};  // retry period of a missing device or socket
  // UDP: one local port per camera (one frame per datagram).
  std::array<platform::UdpLinkConfig, 2> udp;
  TriggerSource trigger_source = TriggerSource::kPulses;
  TriggerGeneratorConfig trigger;  // with kExternal only triggers_per_rev is used (the k < N check)
  AssemblerConfig assembler;
  // A frame held incomplete by a decoder for longer than this after its last byte is ended (flush(): counted
  // as truncated). ICD §1: an idle gap ends an incomplete frame. 0 disables the idle flush (a link loss
  // still flushes).
  std::chrono::nanoseconds idle_flush{std::chrono::milliseconds(10)};
};

// Returns "" if `config` is usable, else what is wrong, with the value and its bound.
std::string validate(const AcquisitionConfig& config);

// What one camera's channel saw. `accepted + never_arrived == triggers closed` (LLR-ACQ-012); the link
// rejections are counted at frame level by the decoder and cannot be attributed to triggers (a corrupted
// frame's counter is not trusted), so they are reported beside, not inside, that sum.
struct CameraChannelCounters {
  CameraCounters assembler;           // accepted, never_arrived, late, duplicate, mismatched, unexpected
  DecoderCounters decoder;            // bytes_in, frames_accepted, bad_crc, bad_length, bad_count, truncated, garbage
  std::uint64_t wrong_camera_id = 0;  // valid frames whose camera id is not this link's camera (discarded)
  std::uint64_t link_opens = 0;       // the first open and every reconnect
  std::uint64_t link_losses = 0;      // device or socket lost after being open
  std::uint64_t idle_flushes = 0;     // decoder flushes by the idle timer
  platform::LinkState link_state = platform::LinkState::kClosed;
};

struct AcquisitionCounters {
  std::uint64_t triggers = 0;        // triggers issued to the assembler and the cameras
  std::uint64_t samples = 0;         // StereoCentroids handed to the sink (== closed triggers)
  std::uint64_t paired = 0;          // complete samples
  std::uint64_t missing = 0;         // MISSING records (incomplete samples)
  std::uint64_t pulses_ignored = 0;  // pulses after stop_triggers() or stop(), or with an external source
  // External source: triggers refused because they do not follow the previous one (seq no + 1, (revolution,
  // k) increasing, k < N, time not decreasing), and triggers ignored (pulse source, or not triggering).
  std::uint64_t external_triggers_rejected = 0;
  std::uint64_t external_triggers_ignored = 0;
  TriggerCounters trigger_generator;  // pulses, late, missing, extrapolated ...
  AssemblerCounters stereo;           // as the assembler counts them
  std::array<CameraChannelCounters, 2> camera{};
};

class AcquisitionComponent {
 public:
  using Strand = boost::asio::strand<boost::asio::io_context::executor_type>;
  // The trigger wire: called on the strand when a trigger fires (after the assembler has opened its sample).
  using TriggerOutput = std::function<void(const Trigger&)>;
  // The next stage: one call per trigger, on the strand; the reference is valid only during the call.
  using SampleSink = std::function<void(const rsms::StereoCentroids&)>;
  // Link state changes, per camera (0 left, 1 right), on the strand.
  using LinkEvent = std::function<void(int camera, platform::LinkState, const std::string& detail)>;

  // Throws std::invalid_argument if `config` is invalid (the message names the bad value).
  AcquisitionComponent(boost::asio::io_context& io, AcquisitionConfig config, SampleSink sink,
                       TriggerOutput trigger_output = {}, LinkEvent link_event = {});
  AcquisitionComponent(const AcquisitionComponent&) = delete;
  AcquisitionComponent& operator=(const AcquisitionComponent&) = delete;
  ~AcquisitionComponent();

  // Opens the links (or starts retrying them) and starts accepting pulses.
  void start();
  // A 1/rev pulse latched at `t` (host steady clock). Pulses must come in time order; one stamped earlier
  // than the generator's last event is taken at that event's time (it can then only be late).
  void on_pulse(std::chrono::nanoseconds t);
  // A trigger issued by the external trigger source (TriggerSource::kExternal), any thread. It is opened in the
  // assembler and handed to the trigger output like a generated one if it follows the previous external
  // trigger: seq_no one more (the first may start anywhere), (revolution, k) strictly increasing, k < N,
  // time not decreasing; otherwise it is refused and counted (external_triggers_rejected).
  void on_external_trigger(const Trigger& trigger);
  // No more triggers (pulses are ignored from now on); frames of triggers already issued are still paired.
  void stop_triggers();
  // Stops the links and timers and closes every open sample as MISSING (kShutdown), then calls `done` on
  // the strand. No callback after `done`.
  void stop(std::function<void()> done = {});

  // Calls `with` on the strand with a consistent snapshot of the counters.
  void read_counters(std::function<void(const AcquisitionCounters&)> with);
  // The counters; only on the strand (e.g. inside a callback) or while the io_context is not running.
  AcquisitionCounters counters() const;
  Strand& strand() { return strand_; }

  // The host steady clock in ns (the time base of every time the component takes or gives).
  static std::chrono::nanoseconds now();

 private:
  struct Channel;
  void handle_bytes(int camera, std::span<const std::byte> bytes, std::chrono::nanoseconds arrival);
  void handle_frame(int camera, const CameraFrame& frame);
  void handle_state(int camera, platform::LinkState state, const std::string& detail);
  void handle_pulse(std::chrono::nanoseconds t);
  void handle_external_trigger(const Trigger& trigger);
  void issue(const Trigger& trigger);
  void run_trigger_generator(std::chrono::nanoseconds now);
  void arm_trigger_timer();
  void arm_deadline_timer();
  void arm_idle_timer(int camera);
  void publish(const StereoSample& sample);

  AcquisitionConfig config_;
  SampleSink sink_;
  TriggerOutput trigger_output_;
  LinkEvent link_event_;
  Strand strand_;
  TriggerGenerator generator_;
  StereoAssembler assembler_;
  boost::asio::steady_timer trigger_timer_;
  boost::asio::steady_timer deadline_timer_;
  std::optional<std::chrono::nanoseconds> armed_trigger_;
  std::optional<std::chrono::nanoseconds> armed_deadline_;
  std::chrono::nanoseconds generator_time_{0};  // the last time given to the generator
  std::optional<Trigger> last_external_;        // the last external trigger accepted
  std::array<std::unique_ptr<Channel>, 2> channels_;
  rsms::StereoCentroids message_;  // reused: no allocation per sample once the blob vectors have grown
  bool started_ = false;
  bool triggering_ = false;
  bool stopped_ = false;
  AcquisitionCounters counters_{};
};

}  // namespace rsms::acquisition
