#include "components/acquisition/frame_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "components/acquisition/big_endian.hpp"
#include "components/acquisition/crc16.hpp"

namespace rsms::acquisition {
namespace {

constexpr std::byte kSync0{kSyncWord >> 8};
constexpr std::byte kSync1{kSyncWord & 0xFF};

using big_endian::u8;
constexpr auto load_be16 = big_endian::load16;
constexpr auto load_be32 = big_endian::load32;
constexpr auto store_be16 = big_endian::store16;

// The length byte is valid iff it is 8 + 6 n with n <= kMaxBlobs.
inline bool valid_length(unsigned length) {
  return length >= kBodyHeaderBytes && length <= kBodyHeaderBytes + kMaxBlobs * kBlobBytes &&
         (length - kBodyHeaderBytes) % kBlobBytes == 0;
}

// Body offsets, from the start of the frame.
constexpr std::size_t kOffLength = 2;
constexpr std::size_t kOffCamera = 3;
constexpr std::size_t kOffCounter = 4;
constexpr std::size_t kOffTrigger = 8;
constexpr std::size_t kOffFlags = 9;
constexpr std::size_t kOffCount = 10;
constexpr std::size_t kOffBlobs = 11;

std::uint16_t quantize(float value, float scale) {
  if (!(value > 0.0F)) return 0;  // also maps NaN to 0
  const float scaled = std::nearbyint(value * scale);
  return scaled >= 65535.0F ? std::uint16_t{65535} : static_cast<std::uint16_t>(scaled);
}

}  // namespace

bool operator==(const CameraFrame& a, const CameraFrame& b) {
  return a.camera_id == b.camera_id && a.frame_counter == b.frame_counter && a.trigger_index == b.trigger_index &&
         a.flags == b.flags && a.blob_count == b.blob_count &&
         std::equal(a.used_blobs().begin(), a.used_blobs().end(), b.used_blobs().begin());
}

std::uint16_t quantize_position(float px) noexcept { return quantize(px, 1 << kFractionBits); }
std::uint16_t quantize_area(float area_px) noexcept { return quantize(area_px, 1.0F); }

CameraFrame quantize(const CameraFrame& frame) noexcept {
  CameraFrame q = frame;
  for (std::size_t i = 0; i < std::min<std::size_t>(q.blob_count, kMaxBlobs); ++i) {
    q.blobs[i].x_px = static_cast<float>(quantize_position(frame.blobs[i].x_px) * kPixelsPerCount);
    q.blobs[i].y_px = static_cast<float>(quantize_position(frame.blobs[i].y_px) * kPixelsPerCount);
    q.blobs[i].area_px = quantize_area(frame.blobs[i].area_px);
  }
  return q;
}

std::size_t encode_frame(const CameraFrame& frame, std::span<std::byte> out) noexcept {
  if (frame.blob_count > kMaxBlobs) return 0;
  const std::size_t size = encoded_size(frame.blob_count);
  if (out.size() < size) return 0;
  std::byte* p = out.data();
  p[0] = kSync0;
  p[1] = kSync1;
  p[kOffLength] = std::byte(kBodyHeaderBytes + kBlobBytes * frame.blob_count);
  p[kOffCamera] = std::byte(frame.camera_id);
  p[kOffCounter + 0] = std::byte(frame.frame_counter >> 24);
  p[kOffCounter + 1] = std::byte((frame.frame_counter >> 16) & 0xFF);
  p[kOffCounter + 2] = std::byte((frame.frame_counter >> 8) & 0xFF);
  p[kOffCounter + 3] = std::byte(frame.frame_counter & 0xFF);
  p[kOffTrigger] = std::byte(frame.trigger_index);
  p[kOffFlags] = std::byte(frame.flags);
  p[kOffCount] = std::byte(frame.blob_count);
  std::byte* b = p + kOffBlobs;
  for (std::size_t i = 0; i < frame.blob_count; ++i, b += kBlobBytes) {
    store_be16(b + 0, quantize_position(frame.blobs[i].x_px));
    store_be16(b + 2, quantize_position(frame.blobs[i].y_px));
    store_be16(b + 4, quantize_area(frame.blobs[i].area_px));
  }
  store_be16(p + size - kCrcBytes, crc16_ibm3740({p, size - kCrcBytes}));
  return size;
}

FrameDecoder::FrameDecoder(Sink sink) : sink_(std::move(sink)) {}

void FrameDecoder::count_reject(Reject why, std::uint64_t candidate_end) {
  if (why == Reject::kBadLength) {
    ++counters_.bad_length;
    return;
  }
  ++counters_.bad_crc;
  // Candidates nested inside an open bad-CRC candidate do not replace it: the outer one is the frame that a
  // later valid frame may prove truncated.
  if (!last_bad_crc_open_ || candidate_end > last_bad_crc_end_) {
    if (!last_bad_crc_open_) last_bad_crc_end_ = candidate_end;
    last_bad_crc_open_ = true;
  }
}

bool FrameDecoder::try_frame(const std::byte* p, std::size_t frame_bytes, std::uint64_t stream_pos) {
  const std::uint16_t sent_crc = load_be16(p + frame_bytes - kCrcBytes);
  if (crc16_ibm3740({p, frame_bytes - kCrcBytes}) != sent_crc) {
    count_reject(Reject::kBadCrc, stream_pos + frame_bytes);
    return false;
  }
  const unsigned count = u8(p[kOffCount]);
  if (kBodyHeaderBytes + kBlobBytes * count != u8(p[kOffLength])) {
    ++counters_.bad_count;
    return false;
  }
  if (last_bad_crc_open_) {
    // A valid frame starting inside the last bad-CRC candidate: that candidate was a frame cut short (or one
    // whose length byte was damaged upwards), not a frame with damaged contents.
    if (stream_pos < last_bad_crc_end_) {
      --counters_.bad_crc;
      ++counters_.truncated;
    }
    last_bad_crc_open_ = false;
  }
  CameraFrame& f = scratch_;
  f.camera_id = static_cast<std::uint8_t>(u8(p[kOffCamera]));
  f.frame_counter = load_be32(p + kOffCounter);
  f.trigger_index = static_cast<std::uint8_t>(u8(p[kOffTrigger]));
  f.flags = static_cast<std::uint8_t>(u8(p[kOffFlags]));
  f.blob_count = static_cast<std::uint8_t>(count);
  const std::byte* b = p + kOffBlobs;
  constexpr float kScale = static_cast<float>(kPixelsPerCount);
  for (unsigned i = 0; i < count; ++i, b += kBlobBytes) {
    f.blobs[i].x_px = static_cast<float>(load_be16(b + 0)) * kScale;
    f.blobs[i].y_px = static_cast<float>(load_be16(b + 2)) * kScale;
    f.blobs[i].area_px = static_cast<float>(load_be16(b + 4));
  }
  ++counters_.frames_accepted;
  sink_(f);
  return true;
}

void FrameDecoder::scan(std::span<const std::byte> bytes) {
  const std::byte* s = bytes.data();
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  while (i < n) {
    const void* hit = std::memchr(s + i, static_cast<int>(kSync0), n - i);
    if (hit == nullptr) {
      counters_.garbage_bytes += n - i;
      break;
    }
    const std::size_t j = static_cast<std::size_t>(static_cast<const std::byte*>(hit) - s);
    counters_.garbage_bytes += j - i;
    const std::size_t avail = n - j;
    if (avail >= 2 && s[j + 1] != kSync1) {
      ++counters_.garbage_bytes;
      i = j + 1;
      continue;
    }
    if (avail >= 3 && !valid_length(u8(s[j + kOffLength]))) {
      count_reject(Reject::kBadLength, stream_pos_ + j + kFramePrefixBytes);
      i = j + 1;
      continue;
    }
    const std::size_t frame_bytes = avail >= 3 ? kMinFrameBytes - kBodyHeaderBytes + u8(s[j + kOffLength]) : 0;
    if (avail < 3 || avail < frame_bytes) {
      // An incomplete frame (or a sync word cut in two) at the end of this chunk: keep it for the next one.
      std::memcpy(buf_.data(), s + j, avail);
      used_ = avail;
      buf_pos_ = stream_pos_ + j;
      i = n;
      break;
    }
    i = try_frame(s + j, frame_bytes, stream_pos_ + j) ? j + frame_bytes : j + 1;
  }
  stream_pos_ += n;
}

void FrameDecoder::feed(std::span<const std::byte> bytes) {
  counters_.bytes_in += bytes.size();
  while (used_ > 0 && !bytes.empty()) {
    // Complete the buffered candidate: first up to its length byte, then up to its CRC.
    std::size_t need = kFramePrefixBytes;
    if (used_ >= kFramePrefixBytes) need = kMinFrameBytes - kBodyHeaderBytes + u8(buf_[kOffLength]);
    const std::size_t take = std::min(need - used_, bytes.size());
    std::memcpy(buf_.data() + used_, bytes.data(), take);
    used_ += take;
    bytes = bytes.subspan(take);
    stream_pos_ += take;
    if (used_ < need) return;  // still incomplete, all input consumed
    bool accepted = false;
    if (used_ >= 2 && buf_[1] != kSync1) {
      ++counters_.garbage_bytes;
    } else if (used_ == kFramePrefixBytes && !valid_length(u8(buf_[kOffLength]))) {
      count_reject(Reject::kBadLength, buf_pos_ + kFramePrefixBytes);
    } else if (used_ == kFramePrefixBytes) {
      continue;  // length known and plausible: go on collecting the frame
    } else {
      accepted = try_frame(buf_.data(), used_, buf_pos_);
    }
    const std::size_t held = used_;
    used_ = 0;
    if (!accepted) {
      // Rescan everything after the rejected sync byte: a real frame may start inside the candidate.
      std::array<std::byte, kMaxFrameBytes> rest;
      std::memcpy(rest.data(), buf_.data() + 1, held - 1);
      const std::uint64_t saved_pos = stream_pos_;
      stream_pos_ = buf_pos_ + 1;
      scan({rest.data(), held - 1});
      stream_pos_ = saved_pos;
    }
  }
  if (!bytes.empty()) scan(bytes);
}

void FrameDecoder::flush() {
  // Discard the held candidate, then rescan what followed its sync byte: complete frames inside it are still
  // delivered; whatever is left incomplete is discarded in turn.
  while (used_ > 0) {
    if (used_ >= kFramePrefixBytes) {
      ++counters_.truncated;
    } else {
      ++counters_.garbage_bytes;
    }
    const std::size_t held = used_;
    used_ = 0;
    std::array<std::byte, kMaxFrameBytes> rest;
    std::memcpy(rest.data(), buf_.data() + 1, held - 1);
    const std::uint64_t saved_pos = stream_pos_;
    stream_pos_ = buf_pos_ + 1;
    scan({rest.data(), held - 1});
    stream_pos_ = saved_pos;
  }
  last_bad_crc_open_ = false;
}

}  // namespace rsms::acquisition
