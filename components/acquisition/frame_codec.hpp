#pragma once
// The camera link frame (docs/camera-link-icd.md): value type, encoder and streaming decoder.
//
// Frame = sync 0xEB 0x90 | length L | camera id | frame counter (u32) | trigger index | flags | blob count n |
//         n x (x u16, y u16, area u16) | CRC-16/IBM-3740 over everything before it.  Big-endian throughout.
// L counts the bytes from the camera id to the last blob: L = 8 + 6 n, n <= kMaxBlobs.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace rsms::acquisition {

inline constexpr std::uint16_t kSyncWord = 0xEB90;
inline constexpr std::size_t kMaxBlobs = 32;
inline constexpr std::size_t kBodyHeaderBytes = 8;  // camera id .. blob count
inline constexpr std::size_t kBlobBytes = 6;
inline constexpr std::size_t kFramePrefixBytes = 3;  // sync word + length byte
inline constexpr std::size_t kCrcBytes = 2;
inline constexpr std::size_t kMinFrameBytes = kFramePrefixBytes + kBodyHeaderBytes + kCrcBytes;  // 13
inline constexpr std::size_t kMaxFrameBytes = kMinFrameBytes + kMaxBlobs * kBlobBytes;           // 205
// Unsigned 10.6 fixed point: 1/64 px steps, 0 .. 1023.984 px (covers 640 x 480 with margin).
inline constexpr int kFractionBits = 6;
inline constexpr double kPixelsPerCount = 1.0 / (1 << kFractionBits);

// Camera ids on the wire.
enum class CameraId : std::uint8_t { kLeft = 0, kRight = 1 };

// Frame flags (ICD §4). Reserved bits are carried through unchanged.
inline constexpr std::uint8_t kFlagBlobsOmitted = 0x01;  // the camera found more blobs than it sent
inline constexpr std::uint8_t kFlagOverexposed = 0x02;   // the camera's saturation alarm (e.g. sunlight)

// One blob, in the distorted image of its camera. Pixel coordinates: origin at the centre of the top-left
// pixel, x right, y down (idl/StereoCentroids.idl Blob).
struct FrameBlob {
  float x_px = 0.0F;
  float y_px = 0.0F;
  float area_px = 0.0F;  // pixel count, an integer on the wire (saturates at 65535)
  friend bool operator==(const FrameBlob&, const FrameBlob&) = default;
};

// One decoded (or to-be-encoded) camera frame. Fixed capacity: no allocation per frame.
struct CameraFrame {
  std::uint8_t camera_id = 0;
  std::uint32_t frame_counter = 0;  // the camera's trigger count (wraps at 2^32)
  std::uint8_t trigger_index = 0;   // k of the trigger the image was taken at, 0..N-1
  std::uint8_t flags = 0;
  std::uint8_t blob_count = 0;  // <= kMaxBlobs
  std::array<FrameBlob, kMaxBlobs> blobs{};

  std::span<const FrameBlob> used_blobs() const { return {blobs.data(), blob_count}; }
  // Equality over the used blobs only (unused slots are don't-care).
  friend bool operator==(const CameraFrame& a, const CameraFrame& b);
};

// Quantisation the wire applies: x, y to the nearest 1/64 px clamped to [0, 65535/64]; area to the nearest
// integer clamped to [0, 65535]. Encoding a frame and decoding it again returns quantize(frame).
std::uint16_t quantize_position(float px) noexcept;
std::uint16_t quantize_area(float area_px) noexcept;
CameraFrame quantize(const CameraFrame& frame) noexcept;

// Bytes of the encoded frame: kMinFrameBytes + 6 * blob_count.
constexpr std::size_t encoded_size(std::size_t blob_count) noexcept { return kMinFrameBytes + blob_count * kBlobBytes; }

// Encodes `frame` into `out`. Returns the number of bytes written, or 0 if blob_count > kMaxBlobs or `out` is
// smaller than encoded_size(blob_count).
std::size_t encode_frame(const CameraFrame& frame, std::span<std::byte> out) noexcept;

// What the decoder accepted and rejected, and why. Counters only grow (until reset()).
struct DecoderCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames_accepted = 0;
  std::uint64_t bad_crc = 0;        // a complete candidate frame whose CRC did not match
  std::uint64_t bad_length = 0;     // a length byte that is not 8 + 6 n with n <= kMaxBlobs
  std::uint64_t bad_count = 0;      // CRC valid but the blob count disagrees with the length byte
  std::uint64_t truncated = 0;      // a frame cut short: the next frame started inside it, or flush() hit it
  std::uint64_t garbage_bytes = 0;  // bytes skipped outside any frame while hunting for a sync word
  std::uint64_t frames_rejected() const { return bad_crc + bad_length + bad_count + truncated; }
};

// Streaming decoder for one link. Feed it bytes as they arrive, in any chunking; it calls the sink once per
// valid frame, in stream order, with a reference valid only during the call.
//
// Resynchronisation: after garbage or a rejected candidate it rescans from the byte after the rejected sync
// word, so a real frame that starts inside garbage or inside a damaged frame is still found.
// Memory: one fixed buffer of kMaxFrameBytes for a frame split across feed() calls; nothing is allocated
// after construction.
class FrameDecoder {
 public:
  using Sink = std::function<void(const CameraFrame&)>;

  explicit FrameDecoder(Sink sink);

  // Consumes all of `bytes`. Bytes of an incomplete frame at the end are kept for the next call.
  void feed(std::span<const std::byte> bytes);

  // Declares the end of the stream (link idle gap, link lost, end of file): a partial frame held in the
  // buffer is discarded and counted as truncated (or as garbage if not even its length byte had arrived).
  void flush();

  const DecoderCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = {}; }
  // Bytes held from an incomplete frame (0..kMaxFrameBytes-1).
  std::size_t buffered() const { return used_; }

 private:
  enum class Reject { kBadCrc, kBadLength };
  // Scans `bytes` (none buffered); keeps a trailing partial frame in buf_.
  void scan(std::span<const std::byte> bytes);
  // Validates a complete candidate (sync at p[0]); delivers it or counts the rejection.
  // Returns true if accepted.
  bool try_frame(const std::byte* p, std::size_t frame_bytes, std::uint64_t stream_pos);
  void count_reject(Reject why, std::uint64_t candidate_end);

  Sink sink_;
  CameraFrame scratch_{};
  std::array<std::byte, kMaxFrameBytes> buf_{};
  std::size_t used_ = 0;
  std::uint64_t stream_pos_ = 0;  // stream offset of the first byte of the span scan() is working on
  std::uint64_t buf_pos_ = 0;     // stream offset of buf_[0]
  // The last rejected-for-CRC candidate, so that it can be reclassified as truncated when a valid frame is
  // found starting inside it.
  std::uint64_t last_bad_crc_end_ = 0;
  bool last_bad_crc_open_ = false;
  DecoderCounters counters_{};
};

}  // namespace rsms::acquisition
