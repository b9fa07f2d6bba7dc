// The camera link codec: layout of the ICD, round trip, every rejection class, resynchronisation, chunking,
// a seeded corruption soak compared with what the encoder sent, and no allocation per frame.
#include "components/acquisition/frame_codec.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "components/acquisition/crc16.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::acquisition;
using Bytes = std::vector<std::byte>;

// An 8-blob frame whose values lie on the 1/64 px grid (exact round trip).
CameraFrame make_frame(std::uint32_t counter, std::uint8_t camera = 0, std::uint8_t k = 3, std::uint8_t blobs = 8) {
  CameraFrame f;
  f.camera_id = camera;
  f.frame_counter = counter;
  f.trigger_index = k;
  f.flags = 0;
  f.blob_count = blobs;
  for (std::uint8_t i = 0; i < blobs; ++i) {
    f.blobs[i] = {static_cast<float>(100 + 40 * (i % 4)) + static_cast<float>(counter % 64) / 64.0F,
                  static_cast<float>(200 + 40 * (i / 4)) + 0.5F, static_cast<float>(300 + i)};
  }
  return f;
}

Bytes encode(const CameraFrame& f) {
  Bytes out(encoded_size(f.blob_count));
  EXPECT_EQ(encode_frame(f, out), out.size());
  return out;
}

void append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

struct Collector {
  std::vector<CameraFrame> frames;
  FrameDecoder decoder{[this](const CameraFrame& f) { frames.push_back(f); }};
  void feed(const Bytes& b) { decoder.feed(b); }
};

TEST(FrameCodec, LayoutMatchesIcdExample) {
  RSMS_VERIFIES("LLR-ACQ-001");
  CameraFrame f;
  f.camera_id = 1;
  f.frame_counter = 0x00012345;
  f.trigger_index = 6;
  f.flags = 0;
  f.blob_count = 2;
  f.blobs[0] = {320.5F, 240.25F, 153.0F};
  f.blobs[1] = {0.015625F, 479.984375F, 65535.0F};
  const Bytes b = encode(f);
  // docs/camera-link-icd.md §7, byte for byte.
  const std::vector<unsigned> expected = {0xEB, 0x90, 0x14, 0x01, 0x00, 0x01, 0x23, 0x45, 0x06, 0x00, 0x02, 0x50, 0x20,
                                          0x3C, 0x10, 0x00, 0x99, 0x00, 0x01, 0x77, 0xFF, 0xFF, 0xFF, 0x18, 0xFF};
  ASSERT_EQ(b.size(), expected.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(std::to_integer<unsigned>(b[i]), expected[i]) << i;
  const std::uint16_t crc = crc16_ibm3740({b.data(), b.size() - 2});
  EXPECT_EQ(std::to_integer<unsigned>(b[b.size() - 2]), crc >> 8u);
  EXPECT_EQ(std::to_integer<unsigned>(b[b.size() - 1]), crc & 0xFFu);
  // A CRC that is not reflected, sent high byte first, gives a zero residue over the whole frame.
  EXPECT_EQ(crc16_ibm3740_update(kCrc16Init, b) == 0, true);
}

TEST(FrameCodec, RoundTripReproducesEveryField) {
  RSMS_VERIFIES("LLR-ACQ-001");
  for (std::uint8_t n : {0, 1, 8, 17, 32}) {
    const CameraFrame sent = make_frame(0xDEADBEEF, 1, 6, n);
    Collector c;
    c.feed(encode(sent));
    ASSERT_EQ(c.frames.size(), 1u) << "blobs " << int(n);
    EXPECT_EQ(c.frames[0], sent);
    EXPECT_EQ(c.decoder.counters().frames_accepted, 1u);
    EXPECT_EQ(c.decoder.counters().frames_rejected(), 0u);
    EXPECT_EQ(c.decoder.counters().garbage_bytes, 0u);
  }
}

TEST(FrameCodec, OffGridValuesRoundToTheNearest64thOfAPixel) {
  RSMS_VERIFIES("LLR-ACQ-001");
  CameraFrame f = make_frame(7);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> px(0.0F, 640.0F);
  for (int i = 0; i < 8; ++i) f.blobs[i] = {px(rng), px(rng) * 0.75F, 321.4F};
  Collector c;
  c.feed(encode(f));
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0], quantize(f));
  for (int i = 0; i < 8; ++i) {
    EXPECT_LE(std::abs(c.frames[0].blobs[i].x_px - f.blobs[i].x_px), 1.0 / 128 + 1e-4);
    EXPECT_LE(std::abs(c.frames[0].blobs[i].y_px - f.blobs[i].y_px), 1.0 / 128 + 1e-4);
    EXPECT_EQ(c.frames[0].blobs[i].area_px, 321.0F);
  }
}

TEST(FrameCodec, QuantisationClampsOutOfRangeValues) {
  RSMS_VERIFIES("LLR-ACQ-001");
  EXPECT_EQ(quantize_position(-3.0F), 0);
  EXPECT_EQ(quantize_position(5000.0F), 65535);
  EXPECT_EQ(quantize_position(std::nanf("")), 0);
  EXPECT_EQ(quantize_area(1e9F), 65535);
  EXPECT_EQ(quantize_position(640.0F), 640 * 64);
}

TEST(FrameCodec, EncoderRefusesTooManyBlobsOrASmallBuffer) {
  RSMS_VERIFIES("LLR-ACQ-001");
  CameraFrame f = make_frame(1);
  Bytes small(encoded_size(8) - 1);
  EXPECT_EQ(encode_frame(f, small), 0u);
  f.blob_count = kMaxBlobs + 1;
  Bytes big(1024);
  EXPECT_EQ(encode_frame(f, big), 0u);
}

TEST(FrameDecoder, DecodesIdenticallyForEverySplitOfTheStream) {
  RSMS_VERIFIES("LLR-ACQ-004");
  Bytes stream;
  std::vector<CameraFrame> sent;
  for (std::uint32_t i = 0; i < 3; ++i) {
    sent.push_back(make_frame(i, 0, static_cast<std::uint8_t>(i)));
    append(stream, encode(sent.back()));
  }
  for (std::size_t a = 0; a <= stream.size(); ++a) {
    for (std::size_t b = a; b <= stream.size(); b += 7) {
      Collector c;
      c.decoder.feed({stream.data(), a});
      c.decoder.feed({stream.data() + a, b - a});
      c.decoder.feed({stream.data() + b, stream.size() - b});
      ASSERT_EQ(c.frames, sent) << "splits " << a << ", " << b;
      EXPECT_EQ(c.decoder.counters().bytes_in, stream.size());
      EXPECT_EQ(c.decoder.buffered(), 0u);
    }
  }
  Collector byte_by_byte;
  for (std::byte b : stream) byte_by_byte.decoder.feed({&b, 1});
  EXPECT_EQ(byte_by_byte.frames, sent);
}

TEST(FrameDecoder, SkipsAndCountsGarbageBeforeAndBetweenFrames) {
  RSMS_VERIFIES("LLR-ACQ-004");
  Bytes stream = {std::byte{0x00}, std::byte{0xEB}, std::byte{0x11}, std::byte{0xEB}};  // 4 garbage bytes
  append(stream, encode(make_frame(1)));
  stream.insert(stream.end(), {std::byte{0x90}, std::byte{0xEB}, std::byte{0xEB}});  // 3 more
  append(stream, encode(make_frame(2)));
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(c.frames[0].frame_counter, 1u);
  EXPECT_EQ(c.frames[1].frame_counter, 2u);
  EXPECT_EQ(c.decoder.counters().garbage_bytes, 7u);
  EXPECT_EQ(c.decoder.counters().frames_rejected(), 0u);
}

TEST(FrameDecoder, RejectsBadCrcAndResynchronisesOnTheNextFrame) {
  RSMS_VERIFIES("LLR-ACQ-003", "LLR-ACQ-004");
  Bytes bad = encode(make_frame(1));
  bad[20] ^= std::byte{0x04};
  Bytes stream = bad;
  append(stream, encode(make_frame(2)));
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].frame_counter, 2u);
  EXPECT_EQ(c.decoder.counters().bad_crc, 1u);
  EXPECT_EQ(c.decoder.counters().frames_rejected(), 1u);
  // The rejected frame's bytes after its sync byte were rescanned and skipped as garbage.
  EXPECT_EQ(c.decoder.counters().garbage_bytes, bad.size() - 1);
}

TEST(FrameDecoder, RejectsALengthByteThatIsNot8Plus6N) {
  RSMS_VERIFIES("LLR-ACQ-003");
  for (unsigned length : {0u, 7u, 9u, 13u, 201u, 206u, 255u}) {
    Bytes bad = encode(make_frame(1));
    bad[2] = std::byte(length);
    Bytes stream = bad;
    append(stream, encode(make_frame(2)));
    Collector c;
    c.feed(stream);
    ASSERT_EQ(c.frames.size(), 1u) << length;
    EXPECT_EQ(c.frames[0].frame_counter, 2u);
    EXPECT_EQ(c.decoder.counters().bad_length, 1u) << length;
    EXPECT_EQ(c.decoder.counters().frames_rejected(), 1u) << length;
  }
}

TEST(FrameDecoder, RejectsABlobCountThatDisagreesWithTheLengthEvenWithAValidCrc) {
  RSMS_VERIFIES("LLR-ACQ-003");
  Bytes bad = encode(make_frame(1));
  bad[10] = std::byte{7};  // 8 blobs sent, 7 claimed
  const std::uint16_t crc = crc16_ibm3740({bad.data(), bad.size() - 2});
  bad[bad.size() - 2] = std::byte(crc >> 8);
  bad[bad.size() - 1] = std::byte(crc & 0xFF);
  Bytes stream = bad;
  append(stream, encode(make_frame(2)));
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].frame_counter, 2u);
  EXPECT_EQ(c.decoder.counters().bad_count, 1u);
  EXPECT_EQ(c.decoder.counters().frames_rejected(), 1u);
}

TEST(FrameDecoder, ATruncatedFrameIsRejectedAndTheFrameInsideItRecovered) {
  RSMS_VERIFIES("LLR-ACQ-003", "LLR-ACQ-004");
  for (std::size_t cut = 3; cut < encoded_size(8); cut += 5) {
    Bytes stream = encode(make_frame(1));
    stream.resize(cut);
    append(stream, encode(make_frame(2)));
    append(stream, encode(make_frame(3)));
    Collector c;
    c.feed(stream);
    ASSERT_EQ(c.frames.size(), 2u) << "cut " << cut;
    EXPECT_EQ(c.frames[0].frame_counter, 2u);
    EXPECT_EQ(c.frames[1].frame_counter, 3u);
    EXPECT_EQ(c.decoder.counters().truncated, 1u) << "cut " << cut;
    EXPECT_EQ(c.decoder.counters().frames_rejected(), 1u) << "cut " << cut;
  }
}

TEST(FrameDecoder, FlushDeliversCompleteFramesHeldInsideADiscardedCandidate) {
  RSMS_VERIFIES("LLR-ACQ-003", "LLR-ACQ-004");
  Bytes stream = encode(make_frame(1));
  stream[2] = std::byte{8 + 6 * 30};  // claims 30 blobs: the candidate swallows the next frame
  append(stream, encode(make_frame(2)));
  Collector c;
  c.feed(stream);
  EXPECT_TRUE(c.frames.empty());
  c.decoder.flush();
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].frame_counter, 2u);
  EXPECT_EQ(c.decoder.counters().truncated, 1u);
  EXPECT_EQ(c.decoder.buffered(), 0u);
}

TEST(FrameDecoder, FlushCountsAPartialFrameAsTruncated) {
  RSMS_VERIFIES("LLR-ACQ-003");
  Bytes partial = encode(make_frame(1));
  partial.resize(30);
  Collector c;
  c.feed(partial);
  EXPECT_EQ(c.decoder.buffered(), 30u);
  c.decoder.flush();
  EXPECT_EQ(c.decoder.buffered(), 0u);
  EXPECT_EQ(c.decoder.counters().truncated, 1u);
  c.feed(encode(make_frame(2)));
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].frame_counter, 2u);
}

TEST(FrameDecoder, NoSingleByteCorruptionIsEverAccepted) {
  RSMS_VERIFIES("LLR-ACQ-003", "LLR-ACQ-004");
  const CameraFrame first = make_frame(1);
  const CameraFrame second = make_frame(2);
  const Bytes good = encode(first);
  for (std::size_t pos = 0; pos < good.size(); ++pos) {
    for (unsigned mask = 1; mask < 256; ++mask) {
      Bytes stream = good;
      stream[pos] ^= std::byte(mask);
      append(stream, encode(second));
      Collector c;
      c.feed(stream);
      c.decoder.flush();  // a length byte damaged upwards leaves the candidate waiting for more bytes
      ASSERT_EQ(c.frames.size(), 1u) << "pos " << pos << " mask " << mask;
      EXPECT_EQ(c.decoder.counters().frames_rejected() + (pos < 2 ? 1 : 0), 1u) << "pos " << pos << " mask " << mask;
      ASSERT_EQ(c.frames[0], second) << "pos " << pos << " mask " << mask;
    }
  }
}

// Seeded and bounded: 20,000 frames with garbage, byte errors, bursts and truncations in random chunks.
TEST(FrameDecoder, SoakNeverAcceptsACorruptedFrameAndRecoversEveryIntactOne) {
  RSMS_VERIFIES("LLR-ACQ-003", "LLR-ACQ-004", "LLR-ACQ-005");
  std::mt19937 rng(20240605);
  std::uniform_int_distribution<int> percent(0, 99);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes stream;
  std::vector<CameraFrame> intact;
  std::size_t damaged = 0;
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const auto n = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, kMaxBlobs)(rng));
    const CameraFrame f = make_frame(i, static_cast<std::uint8_t>(i % 2), static_cast<std::uint8_t>(i % 7), n);
    Bytes b = encode(f);
    const int fate = percent(rng);
    if (fate < 5) {  // one byte error
      b[std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng)] ^= std::byte(1 + byte(rng) % 255);
      ++damaged;
    } else if (fate < 8) {  // a burst of up to 16 bits
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size() - 2)(rng);
      b[at] ^= std::byte(1 + byte(rng) % 255);
      b[at + 1] ^= std::byte(byte(rng));
      ++damaged;
    } else if (fate < 10) {  // truncated
      b.resize(std::uniform_int_distribution<std::size_t>(1, b.size() - 1)(rng));
      ++damaged;
    } else {
      intact.push_back(f);
    }
    append(stream, b);
    if (percent(rng) < 5) {  // random garbage between frames, sometimes containing a sync word
      const int len = std::uniform_int_distribution<int>(1, 300)(rng);
      for (int g = 0; g < len; ++g) stream.push_back(std::byte(byte(rng)));
      if (percent(rng) < 50) stream.insert(stream.end(), {std::byte{0xEB}, std::byte{0x90}});
    }
  }
  Collector c;
  std::size_t at = 0;
  while (at < stream.size()) {
    const std::size_t len = std::min(stream.size() - at, std::uniform_int_distribution<std::size_t>(0, 700)(rng));
    c.decoder.feed({stream.data() + at, len});
    at += len;
  }
  c.decoder.flush();
  EXPECT_EQ(c.frames.size(), intact.size());
  ASSERT_EQ(c.frames, intact);  // nothing corrupted accepted, nothing intact lost, order kept
  const DecoderCounters& k = c.decoder.counters();
  EXPECT_EQ(k.frames_accepted, intact.size());
  EXPECT_EQ(k.bytes_in, stream.size());
  EXPECT_GT(k.bad_crc, 0u);
  EXPECT_GT(k.truncated, 0u);
  EXPECT_GT(k.garbage_bytes, 0u);
  EXPECT_GT(damaged, 1000u);
}

TEST(FrameDecoder, ArbitraryInputNeverCrashesAndDecodingDoesNotAllocate) {
  RSMS_VERIFIES("LLR-ACQ-005");
  std::mt19937 rng(7);
  Bytes noise(1 << 16);
  for (auto& b : noise) b = std::byte(rng() & 0xFF);
  Bytes frames;
  for (std::uint32_t i = 0; i < 1000; ++i) append(frames, encode(make_frame(i)));
  std::size_t count = 0;
  FrameDecoder decoder([&count](const CameraFrame&) { ++count; });
  const std::size_t before = rsms::test::allocation_count();
  decoder.feed({});
  decoder.feed(noise);
  decoder.feed(frames);
  for (std::size_t i = 0; i < frames.size(); i += 13)
    decoder.feed({frames.data() + i, std::min<std::size_t>(13, frames.size() - i)});
  const std::size_t after = rsms::test::allocation_count();
  EXPECT_EQ(after - before, 0u) << "heap allocations on the decode path";
  EXPECT_EQ(count, 2000u);
  EXPECT_LT(decoder.buffered(), kMaxFrameBytes);
}

}  // namespace
