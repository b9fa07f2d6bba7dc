// The trigger-unit link (components/acquisition/docs/trigger-link-icd.md): the ICD's example byte for byte,
// round trip of extreme values, every rejection class, resynchronisation, chunking, the accounting identity,
// refusal of the camera link's frames, no allocation per frame; and the TG firmware model's reports.
#include "components/acquisition/trigger_report_codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <random>
#include <vector>

#include "components/acquisition/crc16.hpp"
#include "components/acquisition/frame_codec.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::acquisition;
using std::chrono::nanoseconds;
using Bytes = std::vector<std::byte>;

TriggerReport make_report(std::uint32_t i, std::uint8_t n = 7) {
  TriggerReport r;
  r.triggers_per_rev = n;
  r.k = static_cast<std::uint8_t>(i % n);
  r.revolution = i / n;
  r.counter = i;
  r.time_us = 1'000'000U + i * 29'254U;
  r.period_us = 204'778;
  r.flags = 0;
  return r;
}

Bytes encode(const TriggerReport& r) {
  Bytes out(kTriggerFrameBytes);
  EXPECT_EQ(encode_trigger_report(r, out), kTriggerFrameBytes);
  return out;
}

void append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

// A frame with a valid CRC whatever was patched into it.
void reseal(Bytes& frame) {
  const std::uint16_t crc = crc16_ibm3740({frame.data(), kTriggerFrameBytes - 2});
  frame[kTriggerFrameBytes - 2] = std::byte(crc >> 8);
  frame[kTriggerFrameBytes - 1] = std::byte(crc & 0xFF);
}

struct Collector {
  std::vector<TriggerReport> reports;
  TriggerReportDecoder decoder{[this](const TriggerReport& r) { reports.push_back(r); }};
  void feed(const Bytes& b) { decoder.feed(b); }
};

// bytes_in = 25 accepted + rejected + garbage + buffered (ICD §6).
void expect_counters_add_up(const TriggerReportDecoder& d) {
  const TriggerDecoderCounters& c = d.counters();
  EXPECT_EQ(c.bytes_in, kTriggerFrameBytes * c.reports_accepted + c.frames_rejected() + c.garbage_bytes + d.buffered());
}

bool same_counters(const TriggerDecoderCounters& a, const TriggerDecoderCounters& b) {
  return a.bytes_in == b.bytes_in && a.reports_accepted == b.reports_accepted && a.bad_crc == b.bad_crc &&
         a.bad_length == b.bad_length && a.bad_type == b.bad_type && a.bad_index == b.bad_index &&
         a.truncated == b.truncated && a.garbage_bytes == b.garbage_bytes;
}

TEST(TriggerReportCodec, LayoutMatchesIcdExample) {
  RSMS_VERIFIES("LLR-ACQ-026");
  TriggerReport r;
  r.revolution = 291;
  r.k = 6;
  r.triggers_per_rev = 7;
  r.counter = 2043;
  r.time_us = 59'613'481;
  r.period_us = 204'778;
  r.flags = kTriggerFlagExtrapolated | kTriggerFlagPulseLost;
  const Bytes b = encode(r);
  // docs/trigger-link-icd.md §8, byte for byte.
  const std::vector<unsigned> expected = {0x14, 0x6F, 0x14, 0x01, 0x03, 0x07, 0x06, 0x00, 0x00, 0x01, 0x23, 0x00, 0x00,
                                          0x07, 0xFB, 0x03, 0x8D, 0xA1, 0x29, 0x00, 0x03, 0x1F, 0xEA, 0xB0, 0x37};
  ASSERT_EQ(b.size(), expected.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(std::to_integer<unsigned>(b[i]), expected[i]) << i;
  // The camera link's CRC, high byte first: zero residue over the whole frame.
  EXPECT_EQ(crc16_ibm3740(b), 0);
  Collector c;
  c.feed(b);
  ASSERT_EQ(c.reports.size(), 1u);
  EXPECT_EQ(c.reports[0], r);
}

TEST(TriggerReportCodec, RoundTripReproducesEveryFieldIncludingExtremes) {
  RSMS_VERIFIES("LLR-ACQ-026");
  std::vector<TriggerReport> sent;
  TriggerReport zero;  // N = 1, k = 0, everything else 0
  sent.push_back(zero);
  TriggerReport max;
  max.revolution = max.counter = max.time_us = max.period_us = 0xFFFFFFFFU;
  max.triggers_per_rev = 255;
  max.k = 254;
  max.flags = 0xFF;  // every flag and every reserved bit
  sent.push_back(max);
  for (std::uint8_t k : {0, 1, 59, 60}) {  // the RSF rate: 61 per revolution
    TriggerReport r = make_report(k, 61);
    r.k = k;
    sent.push_back(r);
  }
  for (std::uint8_t bit = 0; bit < 8; ++bit) {
    TriggerReport r = make_report(100 + bit);
    r.flags = static_cast<std::uint8_t>(1U << bit);
    sent.push_back(r);
  }
  // The counter and the clock across their wrap.
  for (std::uint32_t v : {0xFFFFFFFEU, 0xFFFFFFFFU, 0U, 1U}) {
    TriggerReport r = make_report(3);
    r.counter = v;
    r.time_us = v;
    r.revolution = v;
    sent.push_back(r);
  }
  std::mt19937 rng(26);
  for (int i = 0; i < 5000; ++i) {
    TriggerReport r;
    r.triggers_per_rev = static_cast<std::uint8_t>(1 + rng() % 255);
    r.k = static_cast<std::uint8_t>(rng() % r.triggers_per_rev);
    r.revolution = static_cast<std::uint32_t>(rng());
    r.counter = static_cast<std::uint32_t>(rng());
    r.time_us = static_cast<std::uint32_t>(rng());
    r.period_us = static_cast<std::uint32_t>(rng());
    r.flags = static_cast<std::uint8_t>(rng() & 0xFF);
    sent.push_back(r);
  }
  Bytes stream;
  for (const TriggerReport& r : sent) append(stream, encode(r));
  Collector c;
  c.feed(stream);
  c.decoder.flush();
  EXPECT_EQ(c.reports, sent);
  EXPECT_EQ(c.decoder.counters().frames_rejected(), 0u);
  EXPECT_EQ(c.decoder.counters().garbage_bytes, 0u);
}

TEST(TriggerReportCodec, EncoderRefusesWhatTheDecoderWouldRefuse) {
  RSMS_VERIFIES("LLR-ACQ-026");
  Bytes out(kTriggerFrameBytes);
  TriggerReport r = make_report(0);
  r.triggers_per_rev = 0;
  r.k = 0;
  EXPECT_EQ(encode_trigger_report(r, out), 0u);
  r.triggers_per_rev = 7;
  r.k = 7;
  EXPECT_EQ(encode_trigger_report(r, out), 0u);
  r.k = 6;
  EXPECT_EQ(encode_trigger_report(r, {out.data(), kTriggerFrameBytes - 1}), 0u);
  EXPECT_EQ(encode_trigger_report(r, out), kTriggerFrameBytes);
}

TEST(TriggerReportDecoder, ByteByByteAndRandomChunksDecodeIdentically) {
  RSMS_VERIFIES("LLR-ACQ-027");
  std::mt19937 rng(27);
  Bytes stream;
  std::vector<TriggerReport> sent;
  for (std::uint32_t i = 0; i < 300; ++i) {
    if (i % 7 == 3) {  // garbage between frames, with sync bytes in it
      for (int g = 0; g < 1 + static_cast<int>(rng() % 40); ++g) stream.push_back(std::byte(rng() & 0xFF));
      stream.push_back(std::byte{0x14});
    }
    sent.push_back(make_report(i));
    append(stream, encode(sent.back()));
  }
  Collector whole;
  whole.feed(stream);
  whole.decoder.flush();
  Collector single;
  for (std::byte b : stream) single.decoder.feed({&b, 1});
  single.decoder.flush();
  Collector random;
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 80, stream.size() - at);
    random.decoder.feed({stream.data() + at, n});
    EXPECT_LT(random.decoder.buffered(), kTriggerFrameBytes);
    at += n;
  }
  random.decoder.flush();
  // Random garbage may by chance hold a sync pattern; it may not take a real frame with it.
  EXPECT_EQ(whole.reports, sent);
  EXPECT_EQ(single.reports, whole.reports);
  EXPECT_EQ(random.reports, whole.reports);
  EXPECT_TRUE(same_counters(single.decoder.counters(), whole.decoder.counters()));
  EXPECT_TRUE(same_counters(random.decoder.counters(), whole.decoder.counters()));
  EXPECT_GT(whole.decoder.counters().garbage_bytes, 0u);
  expect_counters_add_up(whole.decoder);
}

TEST(TriggerReportDecoder, GarbageBeforeAndBetweenFramesIsSkippedAndCounted) {
  RSMS_VERIFIES("LLR-ACQ-027");
  const Bytes before = {std::byte{0x00}, std::byte{0x14}, std::byte{0x14}, std::byte{0xFF}, std::byte{0x6F}};
  // A sync word followed by an impossible length: one bad-length rejection, then the hunt goes on.
  const Bytes bad_length = {std::byte{0x14}, std::byte{0x6F}, std::byte{0x15}, std::byte{0x01}};
  Bytes stream = before;
  append(stream, encode(make_report(0)));
  append(stream, bad_length);
  append(stream, encode(make_report(1)));
  stream.push_back(std::byte{0x14});  // a lone sync byte at the end, flushed as garbage
  Collector c;
  c.feed(stream);
  EXPECT_EQ(c.decoder.buffered(), 1u);
  expect_counters_add_up(c.decoder);
  c.decoder.flush();
  ASSERT_EQ(c.reports.size(), 2u);
  EXPECT_EQ(c.reports[0], make_report(0));
  EXPECT_EQ(c.reports[1], make_report(1));
  const TriggerDecoderCounters& n = c.decoder.counters();
  EXPECT_EQ(n.bad_length, 1u);
  EXPECT_EQ(n.garbage_bytes, before.size() + (bad_length.size() - 1) + 1);
  EXPECT_EQ(n.frames_rejected(), 1u);
  expect_counters_add_up(c.decoder);
}

TEST(TriggerReportDecoder, AFlippedBitIsRejectedAndTheNextFrameStillDecoded) {
  RSMS_VERIFIES("LLR-ACQ-027");
  const TriggerReport a = make_report(10), b = make_report(11), c = make_report(12);
  for (std::size_t bit = 0; bit < 8 * kTriggerFrameBytes; ++bit) {
    Bytes damaged = encode(b);
    damaged[bit / 8] ^= std::byte(1U << (bit % 8));
    Bytes stream = encode(a);
    append(stream, damaged);
    append(stream, encode(c));
    Collector col;
    col.feed(stream);
    col.decoder.flush();
    ASSERT_EQ(col.reports.size(), 2u) << "bit " << bit;
    EXPECT_EQ(col.reports[0], a);
    EXPECT_EQ(col.reports[1], c);
    const TriggerDecoderCounters& n = col.decoder.counters();
    const std::size_t offset = bit / 8;
    if (offset < 2) {
      EXPECT_EQ(n.frames_rejected(), 0u) << "a damaged sync word is garbage, bit " << bit;
    } else if (offset == 2) {
      EXPECT_EQ(n.bad_length, 1u) << "bit " << bit;
    } else {
      // The CRC detects every single-bit error.
      EXPECT_EQ(n.bad_crc, 1u) << "bit " << bit;
      EXPECT_EQ(n.frames_rejected(), 1u) << "bit " << bit;
    }
    expect_counters_add_up(col.decoder);
  }
}

TEST(TriggerReportDecoder, ATruncatedFrameIsCountedAndTheNextFrameStillDecoded) {
  RSMS_VERIFIES("LLR-ACQ-027");
  for (std::size_t keep = 1; keep < kTriggerFrameBytes; ++keep) {
    Bytes stream = encode(make_report(0));
    const Bytes cut = encode(make_report(1));
    stream.insert(stream.end(), cut.begin(), cut.begin() + static_cast<std::ptrdiff_t>(keep));
    append(stream, encode(make_report(2)));
    Collector c;
    c.feed(stream);
    c.decoder.flush();
    ASSERT_EQ(c.reports.size(), 2u) << "kept " << keep;
    EXPECT_EQ(c.reports[1], make_report(2));
    const TriggerDecoderCounters& n = c.decoder.counters();
    if (keep >= kTriggerFramePrefixBytes) {
      EXPECT_EQ(n.truncated, 1u) << "kept " << keep;
      EXPECT_EQ(n.bad_crc, 0u) << "kept " << keep;
    }
    expect_counters_add_up(c.decoder);
  }
  // A frame cut short at the end of the stream: truncated at flush().
  Collector c;
  const Bytes frame = encode(make_report(5));
  c.decoder.feed({frame.data(), 20});
  EXPECT_EQ(c.decoder.buffered(), 20u);
  c.decoder.flush();
  EXPECT_TRUE(c.reports.empty());
  EXPECT_EQ(c.decoder.counters().truncated, 1u);
  EXPECT_EQ(c.decoder.buffered(), 0u);
  expect_counters_add_up(c.decoder);
}

TEST(TriggerReportDecoder, BadTypeAndBadIndexWithAValidCrcAreRejected) {
  RSMS_VERIFIES("LLR-ACQ-027");
  Bytes type2 = encode(make_report(1));
  type2[3] = std::byte{0x02};
  reseal(type2);
  Bytes n0 = encode(make_report(2));
  n0[5] = std::byte{0};
  n0[6] = std::byte{0};
  reseal(n0);
  Bytes k_too_big = encode(make_report(3));
  k_too_big[6] = std::byte{7};  // N = 7
  reseal(k_too_big);
  Bytes stream;
  for (const Bytes* f : {&type2, &n0, &k_too_big}) append(stream, *f);
  append(stream, encode(make_report(4)));
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.reports.size(), 1u);
  EXPECT_EQ(c.reports[0], make_report(4));
  EXPECT_EQ(c.decoder.counters().bad_type, 1u);
  EXPECT_EQ(c.decoder.counters().bad_index, 2u);
  EXPECT_EQ(c.decoder.counters().bad_crc, 0u);
  expect_counters_add_up(c.decoder);
}

TEST(TriggerReportDecoder, SeededCorruptionNeverDeliversAReportThatWasNotSent) {
  RSMS_VERIFIES("LLR-ACQ-027");
  std::mt19937 rng(2027);
  std::vector<TriggerReport> sent;
  Bytes stream;
  for (std::uint32_t i = 0; i < 5000; ++i) {
    sent.push_back(make_report(i, 61));
    Bytes f = encode(sent.back());
    const unsigned what = rng() % 100;
    if (what == 0) f[rng() % f.size()] ^= std::byte(1U << (rng() % 8));              // a bit error
    if (what == 1) f.resize(rng() % f.size());                                       // cut short
    if (what == 2) f.insert(f.begin() + rng() % f.size(), std::byte(rng() & 0xFF));  // a stray byte inside
    append(stream, f);
  }
  Collector c;
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 64, stream.size() - at);
    c.decoder.feed({stream.data() + at, n});
    at += n;
  }
  c.decoder.flush();
  // What came out is what was sent, in order, less the damaged frames.
  std::size_t s = 0;
  for (const TriggerReport& r : c.reports) {
    while (s < sent.size() && !(sent[s] == r)) ++s;
    ASSERT_LT(s, sent.size()) << "a report that was not sent";
    ++s;
  }
  EXPECT_GT(c.reports.size(), 4800u);
  EXPECT_GT(c.decoder.counters().frames_rejected(), 50u);
  expect_counters_add_up(c.decoder);
}

TEST(TriggerReportDecoder, CameraLinkFramesOnTheTriggerLinkAreRefused) {
  RSMS_VERIFIES("LLR-ACQ-028");
  Bytes cameras;
  for (std::uint32_t i = 0; i < 200; ++i) {
    CameraFrame f;
    f.camera_id = static_cast<std::uint8_t>(i % 2);
    f.frame_counter = i;
    f.trigger_index = static_cast<std::uint8_t>(i % 7);
    f.blob_count = static_cast<std::uint8_t>(i % 9);
    for (std::uint8_t b = 0; b < f.blob_count; ++b) {
      // Blob 0 carries the trigger link's sync word and length in its x, y: a frame that looks like a report.
      f.blobs[b] = b == 0 ? FrameBlob{0x146F / 64.0F, 0x1401 / 64.0F, 153.0F}
                          : FrameBlob{100.0F + b, 200.0F + static_cast<float>(i % 64) / 64.0F, 300.0F};
    }
    Bytes frame(encoded_size(f.blob_count));
    ASSERT_EQ(encode_frame(f, frame), frame.size());
    append(cameras, frame);
  }
  Collector trigger_link;
  trigger_link.feed(cameras);
  trigger_link.decoder.flush();
  EXPECT_TRUE(trigger_link.reports.empty());
  EXPECT_EQ(trigger_link.decoder.counters().reports_accepted, 0u);
  EXPECT_GT(trigger_link.decoder.counters().bad_crc, 0u) << "the look-alike blobs were candidates";
  expect_counters_add_up(trigger_link.decoder);

  // And the other way round: trigger reports on a camera link.
  Bytes reports;
  for (std::uint32_t i = 0; i < 200; ++i) append(reports, encode(make_report(i)));
  std::size_t frames = 0;
  FrameDecoder camera_link([&frames](const CameraFrame&) { ++frames; });
  camera_link.feed(reports);
  camera_link.flush();
  EXPECT_EQ(frames, 0u);
  EXPECT_EQ(camera_link.counters().frames_accepted, 0u);
}

TEST(TriggerReportDecoder, DecodingDoesNotAllocate) {
  RSMS_VERIFIES("LLR-ACQ-027");
  std::mt19937 rng(5);
  Bytes noise(1 << 14);
  for (auto& b : noise) b = std::byte(rng() & 0xFF);
  Bytes frames;
  for (std::uint32_t i = 0; i < 1000; ++i) append(frames, encode(make_report(i)));
  std::size_t count = 0;
  TriggerReportDecoder decoder([&count](const TriggerReport&) { ++count; });
  const std::size_t before = rsms::test::allocation_count();
  decoder.feed({});
  decoder.feed(noise);
  decoder.feed(frames);
  for (std::size_t i = 0; i < frames.size(); i += 7)
    decoder.feed({frames.data() + i, std::min<std::size_t>(7, frames.size() - i)});
  decoder.flush();
  const std::size_t after = rsms::test::allocation_count();
  EXPECT_EQ(after - before, 0u) << "heap allocations on the decode path";
  EXPECT_GE(count, 2000u);
}

// ---- The TG firmware model ------------------------------------------------------------------------------------

constexpr nanoseconds kPeriod{204'778'157};  // 293 rpm

// Drives the model as the shell would: before each pulse every trigger due by then, then the pulse; at the end
// every trigger due by `end`.
std::vector<FiredTrigger> run(TriggerUnitModel& m, const std::vector<nanoseconds>& pulses, nanoseconds end) {
  std::vector<FiredTrigger> out;
  for (nanoseconds t : pulses) {
    while (auto f = m.poll(t)) out.push_back(*f);
    m.on_pulse(t);
  }
  while (auto f = m.poll(end)) out.push_back(*f);
  return out;
}

std::vector<nanoseconds> pulses(int count, nanoseconds start = nanoseconds{0}, std::vector<int> skip = {}) {
  std::vector<nanoseconds> p;
  for (int i = 0; i < count; ++i) {
    if (std::find(skip.begin(), skip.end(), i) == skip.end()) p.push_back(start + i * kPeriod);
  }
  return p;
}

TEST(TriggerUnitModel, ReportsEveryTriggerWithItsRevolutionIndexCounterTimeAndPeriod) {
  RSMS_VERIFIES("LLR-ACQ-029");
  TriggerUnitModel m;
  const auto fired = run(m, pulses(20), 19 * kPeriod - nanoseconds{1});
  ASSERT_EQ(fired.size(), 18u * 7u);  // revolutions 1..18 (revolution 0 only measures the first period)
  for (std::size_t i = 0; i < fired.size(); ++i) {
    const Trigger& t = fired[i].trigger;
    const TriggerReport& r = fired[i].report;
    EXPECT_EQ(r.revolution, t.revolution);
    EXPECT_EQ(r.k, t.k);
    EXPECT_EQ(r.triggers_per_rev, 7);
    EXPECT_EQ(r.counter, static_cast<std::uint32_t>(t.seq_no));
    EXPECT_EQ(r.time_us, static_cast<std::uint32_t>(t.time.count() / 1000));
    EXPECT_NEAR(r.period_us, 204'778, 1);
    EXPECT_EQ(r.flags, i == 0 ? kTriggerFlagRestart : 0) << i;
  }
  // Through the link and back.
  Bytes stream;
  std::vector<TriggerReport> sent;
  for (const FiredTrigger& f : fired) {
    sent.push_back(f.report);
    append(stream, encode(f.report));
  }
  Collector c;
  c.feed(stream);
  EXPECT_EQ(c.reports, sent);
}

TEST(TriggerUnitModel, ALostPulseIsFlaggedLostADisplacedOneOnlyExtrapolated) {
  RSMS_VERIFIES("LLR-ACQ-029");
  {
    TriggerUnitModel m;
    const auto fired = run(m, pulses(12, nanoseconds{0}, {6}), 12 * kPeriod);
    int lost = 0;
    for (const FiredTrigger& f : fired) {
      const bool extrapolated = f.trigger.extrapolated;
      EXPECT_EQ((f.report.flags & kTriggerFlagExtrapolated) != 0, extrapolated);
      EXPECT_EQ((f.report.flags & kTriggerFlagPulseLost) != 0, extrapolated) << "revolution " << f.report.revolution;
      if (extrapolated) {
        EXPECT_EQ(f.report.revolution, 6u);
        ++lost;
      }
    }
    EXPECT_EQ(lost, 7);
  }
  {
    // The pulse of revolution 6 comes a quarter of a period early: an outlier. Revolution 6 is timed from the
    // prediction (extrapolated) but its pulse was not lost.
    std::vector<nanoseconds> p = pulses(12);
    p[6] -= kPeriod / 4;
    TriggerUnitModel m;
    const auto fired = run(m, p, 12 * kPeriod);
    int extrapolated = 0;
    for (const FiredTrigger& f : fired) {
      EXPECT_EQ(f.report.flags & kTriggerFlagPulseLost, 0) << "revolution " << f.report.revolution;
      if ((f.report.flags & kTriggerFlagExtrapolated) != 0) ++extrapolated;
    }
    EXPECT_EQ(extrapolated, 7);
  }
}

TEST(TriggerUnitModel, ResumedAfterAStopAndRestartAfterAPowerCycle) {
  RSMS_VERIFIES("LLR-ACQ-029");
  TriggerUnitModel m;  // max_extrapolated_revolutions = 2: three pulses lost stop it
  auto fired = run(m, pulses(20, nanoseconds{0}, {6, 7, 8, 9}), 20 * kPeriod);
  EXPECT_EQ(m.generator().counters().stops, 1u);
  int resumed = 0;
  std::uint32_t last_revolution_before = 0;
  for (std::size_t i = 0; i < fired.size(); ++i) {
    const TriggerReport& r = fired[i].report;
    if ((r.flags & kTriggerFlagResumed) != 0) {
      ++resumed;
      EXPECT_GT(r.revolution, last_revolution_before + 1);
      EXPECT_EQ(r.k, 0);
      EXPECT_EQ(r.flags & kTriggerFlagExtrapolated, 0);
    }
    if (resumed == 0) last_revolution_before = r.revolution;
    EXPECT_EQ(r.counter, i);  // the counter goes on through a stop
  }
  EXPECT_EQ(resumed, 1);

  // Power cycle: the counter and the clock start again, and the first report says so.
  const nanoseconds now = 21 * kPeriod;
  m.restart(now);
  fired = run(m, pulses(5, now + kPeriod / 2), now + 5 * kPeriod);  // before the last revolution ends
  ASSERT_FALSE(fired.empty());
  EXPECT_EQ(fired[0].report.counter, 0u);
  EXPECT_EQ(fired[0].report.flags, kTriggerFlagRestart);
  EXPECT_EQ(fired[0].report.time_us, static_cast<std::uint32_t>((fired[0].trigger.time - now).count() / 1000));
  for (std::size_t i = 1; i < fired.size(); ++i) EXPECT_EQ(fired[i].report.flags, 0);
}

TEST(TriggerUnitModel, CounterAndClockWrapModulo2To32) {
  RSMS_VERIFIES("LLR-ACQ-029");
  TriggerUnitConfig config;
  config.first_counter = 0xFFFFFFF0U;
  // The TG clock reads 2^32 us - 1.5 s at time 0, so it wraps during the run.
  config.clock_zero = -(std::chrono::microseconds{0x100000000LL} - std::chrono::milliseconds{1500});
  TriggerUnitModel m(config);
  const auto fired = run(m, pulses(15), 15 * kPeriod);
  ASSERT_GT(fired.size(), 40u);
  bool counter_wrapped = false, clock_wrapped = false;
  for (std::size_t i = 0; i < fired.size(); ++i) {
    EXPECT_EQ(fired[i].report.counter, static_cast<std::uint32_t>(0xFFFFFFF0U + i));
    if (fired[i].report.counter == 0) counter_wrapped = true;
    if (i == 0) continue;
    // The host unwraps by the modular difference, which is the true spacing to within the 1 us rounding.
    const std::uint32_t d_us = fired[i].report.time_us - fired[i - 1].report.time_us;
    const auto d_true = (fired[i].trigger.time - fired[i - 1].trigger.time).count();
    EXPECT_NEAR(static_cast<double>(d_us), static_cast<double>(d_true) / 1000.0, 1.0);
    if (fired[i].report.time_us < fired[i - 1].report.time_us) clock_wrapped = true;
  }
  EXPECT_TRUE(counter_wrapped);
  EXPECT_TRUE(clock_wrapped);
  EXPECT_EQ(trigger_unit_clock_us(nanoseconds{1999}, nanoseconds{0}), 1u);
  EXPECT_EQ(trigger_unit_clock_us(nanoseconds{-1}, nanoseconds{0}), 0xFFFFFFFFU);
}

}  // namespace
