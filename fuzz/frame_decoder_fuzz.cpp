// libFuzzer target for the camera link decoder (LLR-ACQ-005): any byte stream, in any chunking.
// Checks, beyond "no crash, no out-of-bounds access" (AddressSanitizer, UBSan):
//  - the result, frames and counters, does not depend on how the stream is split into feed() calls;
//  - every delivered frame is well formed and survives re-encoding unchanged;
//  - the decoder never holds a whole frame's worth of bytes and counts every byte it was given.
// Input: the first byte chooses the chunk size of the second pass (1..64), the rest is the stream.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "fuzz/fuzz_check.hpp"

using rsms::acquisition::CameraFrame;
using rsms::acquisition::DecoderCounters;
using rsms::acquisition::FrameDecoder;
using rsms::fuzz::fuzz_check;

namespace {
bool same_counters(const DecoderCounters& a, const DecoderCounters& b) {
  return a.bytes_in == b.bytes_in && a.frames_accepted == b.frames_accepted && a.bad_crc == b.bad_crc &&
         a.bad_length == b.bad_length && a.bad_count == b.bad_count && a.truncated == b.truncated &&
         a.garbage_bytes == b.garbage_bytes;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  const std::size_t chunk = 1 + data[0] % 64;
  bytes += 1;
  size -= 1;

  std::vector<CameraFrame> whole;
  FrameDecoder a([&whole](const CameraFrame& f) { whole.push_back(f); });
  a.feed({bytes, size});
  a.flush();

  std::vector<CameraFrame> chunked;
  FrameDecoder b([&chunked](const CameraFrame& f) { chunked.push_back(f); });
  for (std::size_t at = 0; at < size; at += chunk) {
    b.feed({bytes + at, size - at < chunk ? size - at : chunk});
    fuzz_check(b.buffered() < rsms::acquisition::kMaxFrameBytes, "buffered < kMaxFrameBytes");
  }
  b.flush();

  fuzz_check(whole == chunked, "the same frames whole and chunked");
  fuzz_check(same_counters(a.counters(), b.counters()), "the same counters whole and chunked");
  fuzz_check(a.counters().bytes_in == size, "bytes_in counts every byte");
  fuzz_check(a.counters().frames_accepted == whole.size(), "frames_accepted counts the frames delivered");
  for (const CameraFrame& f : whole) {
    fuzz_check(f.blob_count <= rsms::acquisition::kMaxBlobs, "blob_count <= kMaxBlobs");
    std::byte out[rsms::acquisition::kMaxFrameBytes];
    const std::size_t n = rsms::acquisition::encode_frame(f, out);
    fuzz_check(n == rsms::acquisition::encoded_size(f.blob_count), "a delivered frame encodes");
    std::vector<CameraFrame> again;
    FrameDecoder c([&again](const CameraFrame& g) { again.push_back(g); });
    c.feed({out, n});
    fuzz_check(again.size() == 1 && again[0] == f, "a delivered frame re-encodes to itself");
  }
  return 0;
}
