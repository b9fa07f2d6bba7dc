#include "simulation/simulated_camera.hpp"

#include <fcntl.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <cerrno>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rsms::simulation {

namespace asio = boost::asio;
using acquisition::CameraFrame;

const char* to_string(SentStatus status) {
  switch (status) {
    case SentStatus::kSent:
      return "sent";
    case SentStatus::kDropped:
      return "dropped";
    case SentStatus::kStalled:
      return "stalled";
    case SentStatus::kUnplugged:
      return "unplugged";
    case SentStatus::kOverrun:
      return "overrun";
    case SentStatus::kLostInCable:
      return "lost in cable";
  }
  return "?";
}

// --- SentFrameLog ---------------------------------------------------------------------------------------

SentFrameLog::SentFrameLog(std::size_t capacity) : slots_(std::max<std::size_t>(capacity, 1)) {}

void SentFrameLog::count(SentStatus status, bool corrupted) {
  switch (status) {
    case SentStatus::kSent:
      ++counters_.sent;
      break;
    case SentStatus::kDropped:
      ++counters_.dropped;
      break;
    case SentStatus::kStalled:
      ++counters_.stalled;
      break;
    case SentStatus::kUnplugged:
      ++counters_.unplugged;
      break;
    case SentStatus::kOverrun:
      ++counters_.overrun;
      break;
    case SentStatus::kLostInCable:
      ++counters_.lost_in_cable;
      break;
  }
  if (corrupted && status == SentStatus::kSent) ++counters_.corrupted;
}

void SentFrameLog::record(const SentFrame& entry) {
  const std::lock_guard lock(mutex_);
  Slot& slot = slots_[entry.frame.frame_counter % slots_.size()];
  slot.used = true;
  slot.entry = entry;
  ++counters_.triggers;
  count(entry.status, entry.corrupted);
}

std::optional<SentFrame> SentFrameLog::find(std::uint32_t frame_counter) const {
  const std::lock_guard lock(mutex_);
  const Slot& slot = slots_[frame_counter % slots_.size()];
  if (!slot.used || slot.entry.frame.frame_counter != frame_counter) return std::nullopt;
  return slot.entry;
}

std::uint64_t SentFrameLog::mark_lost_in_cable(std::uint64_t stream_offset) {
  const std::lock_guard lock(mutex_);
  std::uint64_t marked = 0;
  for (Slot& slot : slots_) {
    if (!slot.used || slot.entry.status != SentStatus::kSent || slot.entry.stream_begin < stream_offset) continue;
    --counters_.sent;
    if (slot.entry.corrupted) --counters_.corrupted;
    slot.entry.status = SentStatus::kLostInCable;
    count(slot.entry.status, slot.entry.corrupted);
    ++marked;
  }
  return marked;
}

CameraSendCounters SentFrameLog::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

// --- SimulatedCamera ------------------------------------------------------------------------------------

std::string validate(const SimulatedCameraConfig& c) {
  std::ostringstream why;
  if (c.device_path.empty()) {
    why << "device_path is empty";
  } else if (c.processing_delay.count() < 0 || c.processing_jitter.count() < 0) {
    why << "processing_delay and processing_jitter must be >= 0";
  } else if (!(c.faults.byte_error_rate >= 0.0 && c.faults.byte_error_rate <= 1.0)) {
    why << "byte_error_rate = " << c.faults.byte_error_rate << " is outside [0, 1]";
  } else if (!(c.faults.drop_rate >= 0.0 && c.faults.drop_rate <= 1.0)) {
    why << "drop_rate = " << c.faults.drop_rate << " is outside [0, 1]";
  } else if (c.log_capacity < 16) {
    why << "log_capacity = " << c.log_capacity << " must be >= 16";
  } else if (c.max_queued_bytes < acquisition::kMaxFrameBytes) {
    why << "max_queued_bytes = " << c.max_queued_bytes << " must be >= " << acquisition::kMaxFrameBytes;
  }
  return why.str();
}

namespace {
const SimulatedCameraConfig& checked(const SimulatedCameraConfig& c) {
  if (const std::string why = validate(c); !why.empty()) throw std::invalid_argument("SimulatedCameraConfig: " + why);
  return c;
}
std::uint64_t stream_seed(std::uint64_t seed, std::uint8_t camera, std::uint64_t stream) {
  // splitmix64 of the inputs: independent, reproducible streams per camera and purpose.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (1 + camera * 8 + stream);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace

SimulatedCamera::SimulatedCamera(asio::io_context& io, SimulatedCameraConfig config, BlobSource source)
    : config_(checked(config)),
      source_(std::move(source)),
      strand_(asio::make_strand(io)),
      master_(strand_),
      send_timer_(strand_),
      replug_timer_(strand_),
      next_counter_(config_.first_frame_counter),
      drop_rng_(stream_seed(config_.faults.seed, config_.camera_id, 0)),
      byte_rng_(stream_seed(config_.faults.seed, config_.camera_id, 1)),
      jitter_rng_(stream_seed(config_.faults.seed, config_.camera_id, 2)),
      log_(config_.log_capacity) {}

SimulatedCamera::~SimulatedCamera() {
  boost::system::error_code ignored;
  master_.close(ignored);
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (running_) ::unlink(config_.device_path.c_str());
}

void SimulatedCamera::open_pty() {
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    throw std::runtime_error(config_.device_path + ": openpty failed: " + std::strerror(errno));
  }
  // Raw before anyone opens the slave: no echo or translation of the bytes already written.
  termios t{};
  ::tcgetattr(slave, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave, TCSANOW, &t);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  // The symlink is replaced atomically, so the acquisition never sees a half-made path.
  const std::string tmp = config_.device_path + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), config_.device_path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::close(master);
    ::close(slave);
    throw std::runtime_error(config_.device_path + ": cannot link to " + name + ": " + why);
  }
  master_.assign(master);
  slave_fd_ = slave;
  slave_name_ = name;
  ++generation_;
  const std::lock_guard lock(log_.mutex_);
  ++log_.counters_.plugs;
}

void SimulatedCamera::close_pty() {
  boost::system::error_code ignored;
  master_.close(ignored);
  if (slave_fd_ >= 0) ::close(slave_fd_);
  slave_fd_ = -1;
  ::unlink(config_.device_path.c_str());
  ++generation_;  // completions of the closed pty are ignored
  queue_.clear();
  writing_.clear();
  writing_done_ = 0;
  write_in_flight_ = false;
  stream_written_ = stream_enqueued_;  // discarded bytes keep their offsets: later frames start beyond
}

void SimulatedCamera::start() {
  if (running_) return;
  open_pty();  // synchronously: the path exists when start() returns
  running_ = true;
  draw_next_error();
}

void SimulatedCamera::draw_next_error() {
  const double p = config_.faults.byte_error_rate;
  bytes_to_next_error_ =
      p > 0.0 ? std::geometric_distribution<std::uint64_t>(p)(byte_rng_) : std::numeric_limits<std::uint64_t>::max();
}

void SimulatedCamera::set_fault_rates(double byte_error_rate, double drop_rate) {
  if (!(byte_error_rate >= 0.0 && byte_error_rate <= 1.0) || !(drop_rate >= 0.0 && drop_rate <= 1.0)) {
    throw std::invalid_argument("SimulatedCamera: fault rates must be in [0, 1] (byte error rate " +
                                std::to_string(byte_error_rate) + ", drop rate " + std::to_string(drop_rate) + ")");
  }
  asio::post(strand_, [this, byte_error_rate, drop_rate] {
    config_.faults.byte_error_rate = byte_error_rate;
    config_.faults.drop_rate = drop_rate;
    draw_next_error();
  });
}

void SimulatedCamera::stop() {
  asio::post(strand_, [this] {
    if (!running_) return;
    running_ = false;
    send_timer_.cancel();
    replug_timer_.cancel();
    pending_.clear();
    close_pty();
  });
}

void SimulatedCamera::on_trigger(const acquisition::Trigger& trigger) {
  asio::post(strand_, [this, trigger] {
    if (running_) make_frame(trigger);
  });
}

void SimulatedCamera::stall(bool stalled) {
  asio::post(strand_, [this, stalled] { stalled_ = stalled; });
}

void SimulatedCamera::unplug(std::chrono::nanoseconds replug_after) {
  asio::post(strand_, [this, replug_after] { do_unplug(replug_after); });
}

void SimulatedCamera::make_frame(const acquisition::Trigger& trigger) {
  Pending p;
  p.frame.camera_id = config_.camera_id;
  p.frame.frame_counter = next_counter_++;  // counts every trigger, whatever happens to the frame
  p.frame.trigger_index = static_cast<std::uint8_t>(trigger.k);
  if (source_) source_(trigger, config_.camera_id, p.frame);
  auto delay = config_.processing_delay;
  if (config_.processing_jitter.count() > 0) {
    delay += std::chrono::nanoseconds(
        std::uniform_int_distribution<std::int64_t>(0, config_.processing_jitter.count())(jitter_rng_));
  }
  p.due = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(delay);
  // One image processor: frames leave in trigger order.
  if (!pending_.empty()) p.due = std::max(p.due, pending_.back().due);
  pending_.push_back(p);
  arm_timer();
}

void SimulatedCamera::arm_timer() {
  if (timer_armed_ || pending_.empty()) return;
  timer_armed_ = true;
  send_timer_.expires_at(pending_.front().due);
  send_timer_.async_wait(asio::bind_executor(strand_, [this](const boost::system::error_code& ec) {
    timer_armed_ = false;
    if (ec || !running_) return;
    send_due();
  }));
}

void SimulatedCamera::send_due() {
  const auto now = std::chrono::steady_clock::now();
  while (!pending_.empty() && pending_.front().due <= now) {
    send(pending_.front().frame);
    pending_.pop_front();
  }
  write_more();
  arm_timer();
}

void SimulatedCamera::send(const CameraFrame& frame) {
  SentFrame e;
  e.frame = acquisition::quantize(frame);
  const bool drop = std::bernoulli_distribution(config_.faults.drop_rate)(drop_rng_);
  std::array<std::byte, acquisition::kMaxFrameBytes> bytes{};
  const std::size_t n = acquisition::encode_frame(frame, bytes);
  if (unplugged_ || !master_.is_open()) {
    e.status = SentStatus::kUnplugged;
  } else if (stalled_) {
    e.status = SentStatus::kStalled;
  } else if (drop || n == 0) {
    e.status = SentStatus::kDropped;
  } else if (queue_.size() + n > config_.max_queued_bytes) {
    e.status = SentStatus::kOverrun;
  } else {
    // Bit errors: the gap to the next flipped byte is geometric, so the rate is exact per byte.
    std::uint64_t flips = 0;
    const double p = config_.faults.byte_error_rate;
    for (std::size_t i = 0;;) {
      if (bytes_to_next_error_ >= n - i) {
        bytes_to_next_error_ -= n - i;
        break;
      }
      i += bytes_to_next_error_;
      bytes[i] ^= std::byte(1U << std::uniform_int_distribution<int>(0, 7)(byte_rng_));
      ++flips;
      ++i;
      bytes_to_next_error_ = std::geometric_distribution<std::uint64_t>(p)(byte_rng_);
    }
    e.status = SentStatus::kSent;
    e.corrupted = flips > 0;
    e.stream_begin = stream_enqueued_;
    e.stream_end = stream_enqueued_ + n;
    stream_enqueued_ += n;
    queue_.insert(queue_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const std::lock_guard lock(log_.mutex_);
    log_.counters_.bits_flipped += flips;
  }
  log_.record(e);
}

void SimulatedCamera::write_more() {
  if (write_in_flight_ || !master_.is_open()) return;
  if (writing_done_ == writing_.size()) {
    if (queue_.empty()) return;
    std::swap(writing_, queue_);
    queue_.clear();
    writing_done_ = 0;
  }
  write_in_flight_ = true;
  master_.async_write_some(asio::buffer(writing_.data() + writing_done_, writing_.size() - writing_done_),
                           asio::bind_executor(strand_, [this, generation = generation_](
                                                            const boost::system::error_code& ec, std::size_t n) {
                             if (generation != generation_) return;  // the pty was closed meanwhile
                             write_in_flight_ = false;
                             {
                               const std::lock_guard lock(log_.mutex_);
                               log_.counters_.bytes_written += n;
                               if (ec) ++log_.counters_.write_errors;
                             }
                             if (ec) {
                               // The bytes are gone (the decoder sees a cut frame); they keep their stream offsets.
                               stream_written_ += writing_.size() - writing_done_;
                               writing_done_ = writing_.size();
                               return;
                             }
                             writing_done_ += n;
                             stream_written_ += n;
                             write_more();
                           }));
}

void SimulatedCamera::do_unplug(std::chrono::nanoseconds replug_after) {
  if (!running_ || unplugged_) return;
  // What the host has not read yet is lost with the cable: the unread bytes in the pty plus the camera's
  // own queue. Frames that start there never reached the host.
  int unread = 0;
  if (slave_fd_ >= 0 && ::ioctl(slave_fd_, FIONREAD, &unread) != 0) unread = 0;
  const std::uint64_t delivered = stream_written_ - std::min<std::uint64_t>(stream_written_, unread);
  log_.mark_lost_in_cable(delivered);
  close_pty();
  unplugged_ = true;
  replug_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(replug_after));
  replug_timer_.async_wait(asio::bind_executor(strand_, [this](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    open_pty();
    unplugged_ = false;
  }));
}

}  // namespace rsms::simulation
