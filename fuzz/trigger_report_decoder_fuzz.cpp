// libFuzzer target for the trigger-unit link decoder (LLR-ACQ-027): any byte stream, in any chunking.
// Checks, beyond "no crash, no out-of-bounds access" (AddressSanitizer, UBSan):
//  - the result, reports and counters, does not depend on how the stream is split into feed() calls;
//  - every delivered report re-encodes to exactly the 25 bytes it was decoded from, at its place in the stream;
//  - the counters add up to the bytes consumed: bytes_in = 25 accepted + rejected + garbage + buffered, after
//    every feed() and (with nothing buffered) after flush();
//  - the decoder never holds a whole frame.
// Input: the first byte chooses the chunk size of the second pass (1..64), the rest is the stream.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "components/acquisition/trigger_report_codec.hpp"
#include "fuzz/fuzz_check.hpp"

using rsms::acquisition::kTriggerFrameBytes;
using rsms::acquisition::TriggerDecoderCounters;
using rsms::acquisition::TriggerReport;
using rsms::acquisition::TriggerReportDecoder;
using rsms::fuzz::fuzz_check;

namespace {
bool same_counters(const TriggerDecoderCounters& a, const TriggerDecoderCounters& b) {
  return a.bytes_in == b.bytes_in && a.reports_accepted == b.reports_accepted && a.bad_crc == b.bad_crc &&
         a.bad_length == b.bad_length && a.bad_type == b.bad_type && a.bad_index == b.bad_index &&
         a.truncated == b.truncated && a.garbage_bytes == b.garbage_bytes;
}

bool adds_up(const TriggerReportDecoder& d) {
  const TriggerDecoderCounters& c = d.counters();
  return c.bytes_in == kTriggerFrameBytes * c.reports_accepted + c.frames_rejected() + c.garbage_bytes + d.buffered();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  const std::size_t chunk = 1 + data[0] % 64;
  bytes += 1;
  size -= 1;

  // Pass 1, whole.
  std::vector<TriggerReport> whole;
  TriggerReportDecoder a([&whole](const TriggerReport& r) { whole.push_back(r); });
  a.feed({bytes, size});
  fuzz_check(adds_up(a), "counters add up after feed()");
  a.flush();
  fuzz_check(a.buffered() == 0, "nothing buffered after flush()");
  fuzz_check(adds_up(a), "counters add up after flush()");

  // Pass 2, chunked.
  std::vector<TriggerReport> chunked;
  TriggerReportDecoder b([&chunked](const TriggerReport& r) { chunked.push_back(r); });
  for (std::size_t at = 0; at < size; at += chunk) {
    b.feed({bytes + at, size - at < chunk ? size - at : chunk});
    fuzz_check(b.buffered() < kTriggerFrameBytes, "buffered < kTriggerFrameBytes");
    fuzz_check(adds_up(b), "counters add up after every feed()");
  }
  b.flush();

  fuzz_check(whole == chunked, "the same reports whole and chunked");
  fuzz_check(same_counters(a.counters(), b.counters()), "the same counters whole and chunked");
  fuzz_check(a.counters().bytes_in == size, "bytes_in counts every byte");
  fuzz_check(a.counters().reports_accepted == whole.size(), "reports_accepted counts the reports delivered");

  // Every report re-encodes to the bytes it came from. The decoder tries every sync position in stream order and
  // its frames do not overlap, so a report's frame is the first occurrence of its encoding after the previous
  // report's frame.
  std::size_t after_previous = 0;
  for (const TriggerReport& r : whole) {
    std::byte out[kTriggerFrameBytes];
    fuzz_check(rsms::acquisition::encode_trigger_report(r, out) == kTriggerFrameBytes, "a delivered report encodes");
    bool found = false;
    for (std::size_t start = after_previous; start + kTriggerFrameBytes <= size && !found; ++start) {
      if (std::memcmp(bytes + start, out, kTriggerFrameBytes) == 0) {
        found = true;
        after_previous = start + kTriggerFrameBytes;
      }
    }
    fuzz_check(found, "a delivered report re-encodes to the bytes it came from");
  }
  return 0;
}
