#pragma once
// SimulatedCamera: one smart camera of the virtual rig on a real pseudo-terminal (ground side only).
//
// At each trigger (the trigger "wire" is on_trigger(), called by the acquisition's trigger output) the camera
// takes its blobs from a BlobSource (the virtual rig projects the blade pose at the trigger's true azimuth;
// a recording can stand in), builds a CameraFrame with its own frame counter and the trigger index, and after
// its processing delay writes the encoded frame (components/acquisition/frame_codec.hpp, the ICD) into the
// master side of a pseudo-terminal. The acquisition opens the slave side through a stable symlink,
// exactly as it would open an RS-422 adapter, so it reads the bytes real hardware would send.
//
// Faults (seeded, reproducible): random bit flips at a byte error rate, dropped frames, a stall (frames are
// made but not written) and an unplug (the pty is closed and the symlink removed; after a while a new pty
// appears behind the same symlink). The camera keeps counting triggers through every fault, as a powered
// camera whose cable is pulled would.
//
// Ground truth: the SentFrameLog holds, per frame counter, the frame as encoded (quantised, i.e. what a
// correct decoder returns), what happened to it and whether any bit of it was flipped, so a test can prove
// that no corrupted frame was ever accepted. It is a bounded ring (memory stays flat over long runs).
//
// Threading: on_trigger(), stall(), unplug() and stop() may be called from any thread; the work runs on the
// camera's own strand. The log is internally locked. Lifetime: stop() and let the io_context run before
// destroying the camera.
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_generator.hpp"

namespace rsms::simulation {

// What became of one frame the camera made.
enum class SentStatus : std::uint8_t {
  kSent,         // every byte written into the pty (possibly with flipped bits: SentFrame::corrupted)
  kDropped,      // not sent: the drop-rate fault
  kStalled,      // not sent: the camera was stalled
  kUnplugged,    // not sent: no pty (unplugged), or still queued in the camera when it was unplugged
  kOverrun,      // not sent: the camera's output queue was full (the reader did not keep up)
  kLostInCable,  // made for sending, but unread in the pty or still queued when it was unplugged
};
const char* to_string(SentStatus status);

struct SentFrame {
  acquisition::CameraFrame frame;  // as encoded and quantised: what a correct decoder returns
  SentStatus status = SentStatus::kSent;
  bool corrupted = false;          // at least one bit of its bytes was flipped
  std::uint64_t stream_begin = 0;  // byte offsets of the frame in the camera's output stream (kSent)
  std::uint64_t stream_end = 0;
};

struct CameraSendCounters {
  std::uint64_t triggers = 0;  // triggers seen (frames made)
  std::uint64_t sent = 0, dropped = 0, stalled = 0, unplugged = 0, overrun = 0, lost_in_cable = 0;
  std::uint64_t corrupted = 0;     // sent frames with at least one flipped bit
  std::uint64_t bits_flipped = 0;  // over all sent bytes
  std::uint64_t bytes_written = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t plugs = 0;  // ptys created (1 + replugs)
};

// The bounded, locked ring of what the camera made, indexed by frame counter.
class SentFrameLog {
 public:
  explicit SentFrameLog(std::size_t capacity);
  void record(const SentFrame& entry);
  // The entry of `frame_counter`, if it is still in the ring.
  std::optional<SentFrame> find(std::uint32_t frame_counter) const;
  // Marks every kSent entry whose bytes start at or after `stream_offset` as kLostInCable; returns how many.
  std::uint64_t mark_lost_in_cable(std::uint64_t stream_offset);
  CameraSendCounters counters() const;
  std::size_t capacity() const { return slots_.size(); }

 private:
  friend class SimulatedCamera;
  void count(SentStatus status, bool corrupted);
  mutable std::mutex mutex_;
  struct Slot {
    bool used = false;
    SentFrame entry;
  };
  std::vector<Slot> slots_;
  CameraSendCounters counters_{};
};

struct CameraFaults {
  double byte_error_rate = 0.0;  // probability per byte written that one of its bits is flipped, [0, 1]
  double drop_rate = 0.0;        // probability per frame that it is not sent, [0, 1]
  std::uint64_t seed = 1;
};

struct SimulatedCameraConfig {
  std::uint8_t camera_id = 0;  // 0 left, 1 right (ICD)
  std::string device_path;     // the stable symlink to the pty slave that the acquisition opens
  // Image processing time from trigger to first byte (paper §4.3: about 20 ms), plus a uniform jitter in
  // [0, processing_jitter].
  std::chrono::nanoseconds processing_delay{std::chrono::milliseconds(20)};
  std::chrono::nanoseconds processing_jitter{0};
  std::uint32_t first_frame_counter = 0;  // the counter of the first trigger the camera sees
  CameraFaults faults;
  std::size_t log_capacity = 8192;            // entries of the SentFrameLog ring
  std::size_t max_queued_bytes = 256 * 1024;  // output queue; beyond it frames are overrun
};
// Returns "" if `config` is usable, else what is wrong with the value and its bound.
std::string validate(const SimulatedCameraConfig& config);

// Fills `frame.blobs`, `blob_count` and `flags` for the image taken at `trigger` by camera `camera_id`
// (frame_counter and trigger_index are already set). Called on the camera's strand.
using BlobSource =
    std::function<void(const acquisition::Trigger& trigger, std::uint8_t camera_id, acquisition::CameraFrame& frame)>;

class SimulatedCamera {
 public:
  // Throws std::invalid_argument if `config` is invalid.
  SimulatedCamera(boost::asio::io_context& io, SimulatedCameraConfig config, BlobSource source);
  SimulatedCamera(const SimulatedCamera&) = delete;
  SimulatedCamera& operator=(const SimulatedCamera&) = delete;
  ~SimulatedCamera();

  // Creates the pty and the symlink now (the path exists when this returns). Throws std::runtime_error
  // naming the path and the system error when it cannot.
  void start();
  void stop();  // closes the pty and removes the symlink (on the strand)

  // The trigger wire: the camera takes an image now and sends its frame after the processing delay.
  void on_trigger(const acquisition::Trigger& trigger);

  // Stall: while stalled, frames are made (and counted) but not written.
  void stall(bool stalled);
  // Unplug: closes the pty and removes the symlink; after `replug_after` a new pty appears behind the same
  // symlink. Frames due meanwhile are kUnplugged.
  void unplug(std::chrono::nanoseconds replug_after);
  // Changes the byte error and drop rates from the next frame on (a fault campaign's corruption and drops);
  // throws std::invalid_argument outside [0, 1].
  void set_fault_rates(double byte_error_rate, double drop_rate);

  const SentFrameLog& log() const { return log_; }
  const SimulatedCameraConfig& config() const { return config_; }

 private:
  struct Pending {
    std::chrono::steady_clock::time_point due;
    acquisition::CameraFrame frame;
  };
  void open_pty();
  void close_pty();
  void make_frame(const acquisition::Trigger& trigger);
  void arm_timer();
  void send_due();
  void send(const acquisition::CameraFrame& frame);
  void write_more();
  void do_unplug(std::chrono::nanoseconds replug_after);
  void draw_next_error();  // the gap to the next flipped byte at the current byte error rate

  SimulatedCameraConfig config_;
  BlobSource source_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::posix::stream_descriptor master_;
  boost::asio::steady_timer send_timer_;
  boost::asio::steady_timer replug_timer_;
  int slave_fd_ = -1;  // held open so that writes never hit a slave nobody has open
  std::string slave_name_;
  std::deque<Pending> pending_;
  bool timer_armed_ = false;
  std::vector<std::byte> queue_;    // bytes waiting to be written
  std::vector<std::byte> writing_;  // bytes handed to the current async write
  std::size_t writing_done_ = 0;    // of writing_, bytes already written
  bool write_in_flight_ = false;
  std::uint64_t stream_enqueued_ = 0;  // bytes put in the output stream since start (offsets of frames)
  std::uint64_t stream_written_ = 0;   // of those, bytes written into the pty
  std::uint32_t next_counter_ = 0;
  bool running_ = false;
  bool stalled_ = false;
  bool unplugged_ = false;
  std::uint64_t generation_ = 0;  // pty generation: completions of a closed pty are ignored
  std::mt19937_64 drop_rng_;
  std::mt19937_64 byte_rng_;
  std::mt19937_64 jitter_rng_;
  std::uint64_t bytes_to_next_error_ = 0;
  SentFrameLog log_;
};

}  // namespace rsms::simulation
