#include "components/acquisition/acquisition_component.hpp"

#include <algorithm>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rsms::acquisition {

namespace asio = boost::asio;
using std::chrono::nanoseconds;

namespace {

std::chrono::steady_clock::time_point to_time_point(nanoseconds t) {
  return std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(t));
}

const char* camera_name(int camera) { return camera == 0 ? "left" : "right"; }

const AcquisitionConfig& checked(const AcquisitionConfig& config) {
  if (const std::string why = validate(config); !why.empty()) throw std::invalid_argument("AcquisitionConfig: " + why);
  return config;
}

void fill_camera(const CameraCentroids& in, rsms::CameraCentroids& out) {
  out.received(in.received);
  out.frame_counter(in.received ? in.frame_counter : 0U);
  out.frame_flags(in.received ? in.flags : std::uint8_t{0});
  auto& blobs = out.blobs();
  blobs.resize(in.received ? in.blob_count : 0U);  // keeps its capacity: no allocation once grown
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    blobs[i].x_px(in.blobs[i].x_px);
    blobs[i].y_px(in.blobs[i].y_px);
    blobs[i].area_px(in.blobs[i].area_px);
  }
}

}  // namespace

std::string validate(const AcquisitionConfig& c) {
  std::ostringstream why;
  if (c.link == CameraLinkKind::kSerial && (c.serial_devices[0].empty() || c.serial_devices[1].empty())) {
    why << "serial_devices: both the left and the right device path are required";
  } else if (c.link == CameraLinkKind::kSerial && c.serial_devices[0] == c.serial_devices[1]) {
    why << "serial_devices: left and right are the same device '" << c.serial_devices[0] << "'";
  } else if (c.baud_rate == 0) {
    why << "baud_rate = 0 must be > 0";
  } else if (c.reopen_interval <= std::chrono::milliseconds::zero()) {
    why << "reopen_interval = " << c.reopen_interval.count() << " ms must be > 0";
  } else if (c.idle_flush < nanoseconds::zero()) {
    why << "idle_flush = " << c.idle_flush.count() << " ns must be >= 0";
  } else if (const std::string t = validate(c.trigger); !t.empty()) {
    why << "trigger: " << t;
  } else if (const std::string a = validate(c.assembler); !a.empty()) {
    why << "assembler: " << a;
  } else if (c.assembler.triggers_per_rev != c.trigger.triggers_per_rev) {
    why << "assembler.triggers_per_rev = " << c.assembler.triggers_per_rev
        << " must equal trigger.triggers_per_rev = " << c.trigger.triggers_per_rev;
  }
  return why.str();
}

// One camera's link, decoder and idle timer. Touched only on the component's strand, except the link
// itself, which runs on its own strand and posts what it delivers.
struct AcquisitionComponent::Channel {
  Channel(AcquisitionComponent& owner, int camera_index)
      : camera(camera_index),
        decoder([&owner, camera_index](const CameraFrame& f) { owner.handle_frame(camera_index, f); }),
        idle_timer(owner.strand_) {}
  int camera;
  FrameDecoder decoder;
  std::unique_ptr<platform::SerialLink> serial;
  std::unique_ptr<platform::UdpLink> udp;
  asio::steady_timer idle_timer;
  nanoseconds arrival{0};   // arrival time of the bytes being decoded
  std::uint64_t feeds = 0;  // identifies the last feed, for the idle timer
  bool idle_armed = false;
  CameraChannelCounters counters{};
};

nanoseconds AcquisitionComponent::now() {
  return std::chrono::duration_cast<nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
}

AcquisitionComponent::AcquisitionComponent(asio::io_context& io, AcquisitionConfig config, SampleSink sink,
                                           TriggerOutput trigger_output, LinkEvent link_event)
    : config_(checked(config)),
      sink_(std::move(sink)),
      trigger_output_(std::move(trigger_output)),
      link_event_(std::move(link_event)),
      strand_(asio::make_strand(io)),
      generator_(config_.trigger),
      assembler_(config_.assembler, [this](const StereoSample& s) { publish(s); }),
      trigger_timer_(strand_),
      deadline_timer_(strand_) {
  for (int cam = 0; cam < 2; ++cam) {
    auto ch = std::make_unique<Channel>(*this, cam);
    auto on_state = [this, cam](platform::LinkState s, const std::string& detail) {
      asio::post(strand_, [this, cam, s, detail] { handle_state(cam, s, detail); });
    };
    if (config_.link == CameraLinkKind::kSerial) {
      platform::SerialLinkConfig sc{config_.serial_devices[cam], config_.baud_rate, config_.reopen_interval};
      ch->serial = std::make_unique<platform::SerialLink>(
          io, sc,
          [this, cam](std::span<const std::byte> b) {
            // On the link's strand: stamp the arrival, copy, and hand over to the component's strand.
            asio::post(strand_, [this, cam, bytes = std::vector<std::byte>(b.begin(), b.end()), t = now()] {
              handle_bytes(cam, bytes, t);
            });
          },
          on_state);
    } else {
      platform::UdpLinkConfig uc = config_.udp[cam];
      uc.reopen_interval = config_.reopen_interval;
      ch->udp = std::make_unique<platform::UdpLink>(
          io, uc,
          [this, cam](std::span<const std::byte> b, const asio::ip::udp::endpoint&) {
            asio::post(strand_, [this, cam, bytes = std::vector<std::byte>(b.begin(), b.end()), t = now()] {
              handle_bytes(cam, bytes, t);
            });
          },
          on_state);
    }
    channels_[cam] = std::move(ch);
  }
}

AcquisitionComponent::~AcquisitionComponent() = default;

void AcquisitionComponent::start() {
  asio::post(strand_, [this] {
    if (started_ || stopped_) return;
    started_ = true;
    triggering_ = true;
    for (auto& ch : channels_) {
      if (ch->serial) ch->serial->start();
      if (ch->udp) ch->udp->start();
    }
  });
}

void AcquisitionComponent::on_pulse(nanoseconds t) {
  asio::post(strand_, [this, t] { handle_pulse(t); });
}

void AcquisitionComponent::on_external_trigger(const Trigger& trigger) {
  asio::post(strand_, [this, trigger] { handle_external_trigger(trigger); });
}

void AcquisitionComponent::stop_triggers() {
  asio::post(strand_, [this] {
    triggering_ = false;
    trigger_timer_.cancel();
    armed_trigger_.reset();
  });
}

void AcquisitionComponent::stop(std::function<void()> done) {
  asio::post(strand_, [this, done = std::move(done)] {
    if (!stopped_) {
      stopped_ = true;
      triggering_ = false;
      trigger_timer_.cancel();
      deadline_timer_.cancel();
      armed_trigger_.reset();
      armed_deadline_.reset();
      for (auto& ch : channels_) {
        ch->idle_timer.cancel();
        if (ch->serial) ch->serial->stop();
        if (ch->udp) ch->udp->stop();
        ch->decoder.flush();  // a frame cut by the stop is counted as truncated, never half-delivered
      }
      // Every trigger still open ends as one MISSING record (kShutdown).
      assembler_.close_all();
    }
    if (done) done();
  });
}

void AcquisitionComponent::read_counters(std::function<void(const AcquisitionCounters&)> with) {
  asio::post(strand_, [this, with = std::move(with)] { with(counters()); });
}

AcquisitionCounters AcquisitionComponent::counters() const {
  AcquisitionCounters c = counters_;
  c.trigger_generator = generator_.counters();
  c.stereo = assembler_.counters();
  for (int cam = 0; cam < 2; ++cam) {
    c.camera[cam] = channels_[cam]->counters;
    c.camera[cam].assembler = c.stereo.camera[cam];
    c.camera[cam].decoder = channels_[cam]->decoder.counters();
  }
  return c;
}

// --- trigger path ---------------------------------------------------------------------------------------

void AcquisitionComponent::handle_pulse(nanoseconds t) {
  if (!triggering_ || stopped_ || config_.trigger_source != TriggerSource::kPulses) {
    ++counters_.pulses_ignored;
    return;
  }
  // The generator takes calls in time order; the pulse's hardware time is kept unless the generator has
  // already been run past it (then the pulse is late by at most that margin).
  const nanoseconds at = std::max(t, generator_time_);
  run_trigger_generator(at);  // triggers due before the pulse go first (TriggerGenerator contract)
  generator_.on_pulse(at);
  arm_trigger_timer();
}

void AcquisitionComponent::run_trigger_generator(nanoseconds at) {
  generator_time_ = std::max(generator_time_, at);
  while (const std::optional<Trigger> trigger = generator_.poll(generator_time_)) issue(*trigger);
  arm_deadline_timer();
}

void AcquisitionComponent::issue(const Trigger& trigger) {
  ++counters_.triggers;
  assembler_.on_trigger(trigger);  // the sample exists before any camera can answer
  if (trigger_output_) trigger_output_(trigger);
}

void AcquisitionComponent::handle_external_trigger(const Trigger& t) {
  if (!triggering_ || stopped_ || config_.trigger_source != TriggerSource::kExternal) {
    ++counters_.external_triggers_ignored;
    return;
  }
  const bool k_ok = t.k < config_.trigger.triggers_per_rev;
  const bool follows = !last_external_ || (t.seq_no == last_external_->seq_no + 1 && t.time >= last_external_->time &&
                                           (t.revolution > last_external_->revolution ||
                                            (t.revolution == last_external_->revolution && t.k > last_external_->k)));
  if (!k_ok || !follows) {
    ++counters_.external_triggers_rejected;
    return;
  }
  last_external_ = t;
  issue(t);
  arm_deadline_timer();
}

void AcquisitionComponent::arm_trigger_timer() {
  const std::optional<nanoseconds> next = triggering_ ? generator_.next_event_time() : std::nullopt;
  if (next == armed_trigger_) return;
  armed_trigger_ = next;
  if (!next) {
    trigger_timer_.cancel();
    return;
  }
  trigger_timer_.expires_at(to_time_point(*next));
  trigger_timer_.async_wait([this, at = *next](const boost::system::error_code& ec) {
    // A stale expiry (re-armed after it had already fired) is recognised by its time.
    if (ec || stopped_ || !triggering_ || armed_trigger_ != at) return;
    armed_trigger_.reset();
    // Run the generator at the event's own time, not the (later) wake-up time: a pulse latched between the
    // two must still be in order.
    run_trigger_generator(at);
    arm_trigger_timer();
  });
}

// --- frame path -----------------------------------------------------------------------------------------

void AcquisitionComponent::handle_bytes(int camera, std::span<const std::byte> bytes, nanoseconds arrival) {
  if (stopped_) return;
  Channel& ch = *channels_[camera];
  ch.arrival = arrival;
  ++ch.feeds;
  ch.decoder.feed(bytes);
  if (ch.udp) ch.decoder.flush();  // one frame per datagram: a short datagram is a truncated frame
  arm_deadline_timer();
  if (ch.decoder.buffered() > 0) arm_idle_timer(camera);
}

void AcquisitionComponent::handle_frame(int camera, const CameraFrame& frame) {
  Channel& ch = *channels_[camera];
  if (frame.camera_id != camera) {
    // ICD §1: the link, not the frame, says which camera it is; a frame naming another camera is discarded.
    ++ch.counters.wrong_camera_id;
    return;
  }
  assembler_.on_frame(frame, ch.arrival);
}

void AcquisitionComponent::arm_idle_timer(int camera) {
  if (config_.idle_flush == nanoseconds::zero()) return;
  Channel& ch = *channels_[camera];
  ch.idle_armed = true;
  ch.idle_timer.expires_at(to_time_point(ch.arrival + config_.idle_flush));
  ch.idle_timer.async_wait([this, camera, feeds = ch.feeds](const boost::system::error_code& ec) {
    Channel& c = *channels_[camera];
    // Only if no byte came since the timer was armed for this feed.
    if (ec || stopped_ || feeds != c.feeds) return;
    c.idle_armed = false;
    if (c.decoder.buffered() == 0) return;
    ++c.counters.idle_flushes;
    c.decoder.flush();
  });
}

void AcquisitionComponent::handle_state(int camera, platform::LinkState state, const std::string& detail) {
  Channel& ch = *channels_[camera];
  if (state == platform::LinkState::kOpen) ++ch.counters.link_opens;
  if (state == platform::LinkState::kDown && ch.counters.link_state == platform::LinkState::kOpen) {
    ++ch.counters.link_losses;
  }
  if (state != platform::LinkState::kOpen) ch.decoder.flush();  // bytes of a lost device never join the next
  ch.counters.link_state = state;
  if (link_event_ && !stopped_) link_event_(camera, state, std::string(camera_name(camera)) + ": " + detail);
}

// --- output ---------------------------------------------------------------------------------------------

void AcquisitionComponent::arm_deadline_timer() {
  const std::optional<nanoseconds> next = stopped_ ? std::nullopt : assembler_.next_deadline();
  if (next == armed_deadline_) return;
  armed_deadline_ = next;
  if (!next) {
    deadline_timer_.cancel();
    return;
  }
  deadline_timer_.expires_at(to_time_point(*next));
  deadline_timer_.async_wait([this, at = *next](const boost::system::error_code& ec) {
    if (ec || stopped_ || armed_deadline_ != at) return;
    armed_deadline_.reset();
    assembler_.advance(at);  // closes exactly the samples due by this deadline
    arm_deadline_timer();
  });
}

void AcquisitionComponent::publish(const StereoSample& s) {
  rsms::StereoCentroids& m = message_;
  m.blade_id(s.blade_id);
  m.seq_no(s.seq_no);
  m.revolution(s.revolution);
  m.k(s.k);
  m.triggers_per_rev(s.triggers_per_rev);
  m.azimuth_deg(s.azimuth_deg);
  m.trigger_time_ns(s.trigger_time.count());
  m.trigger_extrapolated(s.trigger_extrapolated);
  m.complete(s.complete);
  fill_camera(s.left, m.left());
  fill_camera(s.right, m.right());
  std::string reason = describe_reason(s);
  if (reason.size() > 128) reason.resize(128);  // string<128> on the wire
  m.reason(reason);
  m.frame_bytes_time_ns(s.frame_bytes_time.count());
  ++counters_.samples;
  ++(s.complete ? counters_.paired : counters_.missing);
  if (sink_) sink_(m);
}

}  // namespace rsms::acquisition
