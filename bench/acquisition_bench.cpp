// Acquisition core throughput: frame decoding (target >= 5 M frames/s, LLR-ACQ-017; and its cost against the
// blob count, 8 to 32), encoding, and stereo assembly. Run: rsms_acquisition_bench --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "components/acquisition/crc16.hpp"
#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/stereo_assembler.hpp"

namespace {

using namespace rsms::acquisition;

CameraFrame eight_blob_frame(std::uint32_t counter, std::uint8_t camera = 0) {
  CameraFrame f;
  f.camera_id = camera;
  f.frame_counter = counter;
  f.trigger_index = static_cast<std::uint8_t>(counter % 7);
  f.blob_count = 8;
  for (int i = 0; i < 8; ++i) f.blobs[i] = {100.0F + 40 * (i % 4) + 0.3F, 200.0F + 40 * (i / 4) + 0.7F, 300.0F + i};
  return f;
}

// 1000 back-to-back 8-blob frames (61 bytes each).
std::vector<std::byte> thousand_frame_stream() {
  std::vector<std::byte> stream;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    std::byte buf[kMaxFrameBytes];
    const std::size_t n = encode_frame(eight_blob_frame(i), buf);
    stream.insert(stream.end(), buf, buf + n);
  }
  return stream;
}

// The 1000-frame stream fed in 4 kB chunks like serial reads.
void BM_DecodeFrames(benchmark::State& state) {
  const std::vector<std::byte> stream = thousand_frame_stream();
  std::uint64_t sum = 0;
  FrameDecoder decoder([&sum](const CameraFrame& f) { sum += f.frame_counter; });
  for (auto _ : state) {
    for (std::size_t at = 0; at < stream.size(); at += 4096) {
      decoder.feed({stream.data() + at, std::min<std::size_t>(4096, stream.size() - at)});
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  if (decoder.counters().frames_rejected() != 0) state.SkipWithError("decoder rejected a valid frame");
}
BENCHMARK(BM_DecodeFrames);

// Peer: CRC-16 over the same stream in the same chunks, the floor of any decoder that checks every frame (the
// decoder also finds the frame boundaries, checks the lengths and fields and builds the frames).
void BM_DecodeFrames_Crc16Only(benchmark::State& state) {
  const std::vector<std::byte> stream = thousand_frame_stream();
  for (auto _ : state) {
    std::uint16_t crc = kCrc16Init;
    for (std::size_t at = 0; at < stream.size(); at += 4096)
      crc = crc16_ibm3740_update(crc, {stream.data() + at, std::min<std::size_t>(4096, stream.size() - at)});
    benchmark::DoNotOptimize(crc);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_DecodeFrames_Crc16Only);

// Scaling (issue 9 item 2): the same 1000-frame stream with 8 to 32 blobs per frame (the link's maximum).
void BM_DecodeFrames_BlobCount(benchmark::State& state) {
  const auto blobs = static_cast<std::uint8_t>(state.range(0));
  std::vector<std::byte> stream;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    CameraFrame f = eight_blob_frame(i);
    f.blob_count = blobs;
    for (int b = 8; b < blobs; ++b) f.blobs[b] = {20.0F + 19.0F * b, 400.0F + 0.5F * b, 150.0F + b};
    std::byte buf[kMaxFrameBytes];
    const std::size_t n = encode_frame(f, buf);
    stream.insert(stream.end(), buf, buf + n);
  }
  std::uint64_t sum = 0;
  FrameDecoder decoder([&sum](const CameraFrame& f) { sum += f.blob_count; });
  for (auto _ : state) {
    for (std::size_t at = 0; at < stream.size(); at += 4096) {
      decoder.feed({stream.data() + at, std::min<std::size_t>(4096, stream.size() - at)});
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  if (decoder.counters().frames_rejected() != 0) state.SkipWithError("decoder rejected a valid frame");
}
BENCHMARK(BM_DecodeFrames_BlobCount)->DenseRange(8, 32, 8);

void BM_EncodeFrame(benchmark::State& state) {
  const CameraFrame f = eight_blob_frame(42);
  std::byte buf[kMaxFrameBytes];
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_frame(f, buf));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_EncodeFrame);

// One trigger plus its two frames, paired and emitted.
void BM_AssembleStereoSample(benchmark::State& state) {
  std::uint64_t complete = 0;
  StereoAssembler assembler({}, [&complete](const StereoSample& s) { complete += s.complete; });
  CameraFrame left = eight_blob_frame(0, 0);
  CameraFrame right = eight_blob_frame(0, 1);
  std::uint64_t seq = 0;
  for (auto _ : state) {
    Trigger t;
    t.seq_no = seq;
    t.k = static_cast<std::uint16_t>(seq % 7);
    t.time = std::chrono::nanoseconds(static_cast<std::int64_t>(seq) * 28'000'000);
    assembler.on_trigger(t);
    left.frame_counter = right.frame_counter = static_cast<std::uint32_t>(seq);
    left.trigger_index = right.trigger_index = static_cast<std::uint8_t>(t.k);
    assembler.on_frame(left, t.time + std::chrono::milliseconds(20));
    assembler.on_frame(right, t.time + std::chrono::milliseconds(21));
    ++seq;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  if (complete != seq) state.SkipWithError("a sample was not paired");
}
BENCHMARK(BM_AssembleStereoSample);

}  // namespace

BENCHMARK_MAIN();
