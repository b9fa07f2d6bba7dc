// libFuzzer target for the camera link decoder (LLR-ACQ-005): any byte stream, in any chunking.
// Checks, beyond "no crash, no out-of-bounds access" (AddressSanitizer, UBSan):
//  - the result does not depend on how the stream is split into feed() calls;
//  - every delivered frame is well formed and survives re-encoding unchanged;
//  - the decoder never holds a whole frame's worth of bytes and counts every byte it was given.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "components/acquisition/frame_codec.hpp"

using rsms::acquisition::CameraFrame;
using rsms::acquisition::FrameDecoder;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  // The first byte chooses the chunk size of the second pass.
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
    check(b.buffered() < rsms::acquisition::kMaxFrameBytes);
  }
  b.flush();

  check(whole == chunked);
  check(a.counters().bytes_in == size && b.counters().bytes_in == size);
  check(a.counters().frames_accepted == whole.size());
  for (const CameraFrame& f : whole) {
    check(f.blob_count <= rsms::acquisition::kMaxBlobs);
    std::byte out[rsms::acquisition::kMaxFrameBytes];
    const std::size_t n = rsms::acquisition::encode_frame(f, out);
    check(n == rsms::acquisition::encoded_size(f.blob_count));
    std::vector<CameraFrame> again;
    FrameDecoder c([&again](const CameraFrame& g) { again.push_back(g); });
    c.feed({out, n});
    check(again.size() == 1 && again[0] == f);
  }
  return 0;
}
