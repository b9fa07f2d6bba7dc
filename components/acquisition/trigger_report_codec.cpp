#include "components/acquisition/trigger_report_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "components/acquisition/big_endian.hpp"
#include "components/acquisition/crc16.hpp"

namespace rsms::acquisition {
namespace {

constexpr std::byte kSync0{kTriggerSyncWord >> 8};
constexpr std::byte kSync1{kTriggerSyncWord & 0xFF};

// Offsets from the start of the frame (ICD §2).
constexpr std::size_t kOffLength = 2;
constexpr std::size_t kOffType = 3;
constexpr std::size_t kOffFlags = 4;
constexpr std::size_t kOffTriggersPerRev = 5;
constexpr std::size_t kOffK = 6;
constexpr std::size_t kOffRevolution = 7;
constexpr std::size_t kOffCounter = 11;
constexpr std::size_t kOffTime = 15;
constexpr std::size_t kOffPeriod = 19;
constexpr std::size_t kOffCrc = 23;
static_assert(kOffCrc + 2 == kTriggerFrameBytes);
static_assert(kOffCrc - kTriggerFramePrefixBytes == kTriggerBodyBytes);

using big_endian::u8;
constexpr auto load_be32 = big_endian::load32;
constexpr auto store_be32 = big_endian::store32;

bool valid_index(unsigned triggers_per_rev, unsigned k) { return triggers_per_rev != 0 && k < triggers_per_rev; }

}  // namespace

std::size_t encode_trigger_report(const TriggerReport& r, std::span<std::byte> out) noexcept {
  if (out.size() < kTriggerFrameBytes || !valid_index(r.triggers_per_rev, r.k)) return 0;
  std::byte* p = out.data();
  p[0] = kSync0;
  p[1] = kSync1;
  p[kOffLength] = std::byte(kTriggerBodyBytes);
  p[kOffType] = std::byte(kTriggerReportType);
  p[kOffFlags] = std::byte(r.flags);
  p[kOffTriggersPerRev] = std::byte(r.triggers_per_rev);
  p[kOffK] = std::byte(r.k);
  store_be32(p + kOffRevolution, r.revolution);
  store_be32(p + kOffCounter, r.counter);
  store_be32(p + kOffTime, r.time_us);
  store_be32(p + kOffPeriod, r.period_us);
  const std::uint16_t crc = crc16_ibm3740({p, kOffCrc});
  big_endian::store16(p + kOffCrc, crc);
  return kTriggerFrameBytes;
}

TriggerReportDecoder::TriggerReportDecoder(Sink sink) : sink_(std::move(sink)) {}

bool TriggerReportDecoder::try_frame(const std::byte* p, std::uint64_t pos) {
  const std::uint16_t sent_crc = big_endian::load16(p + kOffCrc);
  if (crc16_ibm3740({p, kOffCrc}) != sent_crc) {
    ++counters_.bad_crc;
    // A candidate starting inside an open bad-CRC candidate does not replace it: the outer one is the frame
    // that a later valid frame may prove truncated.
    if (!last_bad_crc_open_) last_bad_crc_end_ = pos + kTriggerFrameBytes;
    last_bad_crc_open_ = true;
    return false;
  }
  if (u8(p[kOffType]) != kTriggerReportType) {
    ++counters_.bad_type;
    return false;
  }
  if (!valid_index(u8(p[kOffTriggersPerRev]), u8(p[kOffK]))) {
    ++counters_.bad_index;
    return false;
  }
  if (last_bad_crc_open_) {
    // A valid frame starting inside the last bad-CRC candidate: that candidate was a frame cut short, not a
    // frame with damaged contents.
    if (pos < last_bad_crc_end_) {
      --counters_.bad_crc;
      ++counters_.truncated;
    }
    last_bad_crc_open_ = false;
  }
  TriggerReport& r = scratch_;
  r.flags = static_cast<std::uint8_t>(u8(p[kOffFlags]));
  r.triggers_per_rev = static_cast<std::uint8_t>(u8(p[kOffTriggersPerRev]));
  r.k = static_cast<std::uint8_t>(u8(p[kOffK]));
  r.revolution = load_be32(p + kOffRevolution);
  r.counter = load_be32(p + kOffCounter);
  r.time_us = load_be32(p + kOffTime);
  r.period_us = load_be32(p + kOffPeriod);
  ++counters_.reports_accepted;
  sink_(r);
  return true;
}

void TriggerReportDecoder::drop_front(std::size_t n) {
  std::memmove(buf_.data(), buf_.data() + n, used_ - n);
  used_ -= n;
  buf_pos_ += n;
}

void TriggerReportDecoder::scan() {
  std::size_t i = 0;
  while (i < used_) {
    const void* hit = std::memchr(buf_.data() + i, static_cast<int>(kSync0), used_ - i);
    const std::size_t j =
        hit == nullptr ? used_ : static_cast<std::size_t>(static_cast<const std::byte*>(hit) - buf_.data());
    counters_.garbage_bytes += j - i;
    i = j;
    const std::size_t avail = used_ - i;
    if (avail < 2) break;  // nothing left, or a lone first sync byte: wait for the next
    if (buf_[i + 1] != kSync1) {
      ++counters_.garbage_bytes;
      ++i;
      continue;
    }
    if (avail < kTriggerFramePrefixBytes) break;
    if (u8(buf_[i + kOffLength]) != kTriggerBodyBytes) {
      ++counters_.bad_length;
      ++i;
      continue;
    }
    if (avail < kTriggerFrameBytes) break;  // an incomplete frame: keep it for the next feed()
    i += try_frame(buf_.data() + i, buf_pos_ + i) ? kTriggerFrameBytes : 1;
  }
  drop_front(i);
}

void TriggerReportDecoder::feed(std::span<const std::byte> bytes) {
  counters_.bytes_in += bytes.size();
  while (!bytes.empty()) {
    // The buffer holds less than a frame after each scan(), so every pass takes at least a frame's worth.
    const std::size_t take = std::min(buf_.size() - used_, bytes.size());
    std::memcpy(buf_.data() + used_, bytes.data(), take);
    used_ += take;
    bytes = bytes.subspan(take);
    scan();
  }
}

void TriggerReportDecoder::flush() {
  // Discard the held candidate's first byte, then hunt through the rest: whatever is left incomplete is
  // discarded in turn.
  while (used_ > 0) {
    if (used_ >= kTriggerFramePrefixBytes) {
      ++counters_.truncated;
    } else {
      ++counters_.garbage_bytes;
    }
    drop_front(1);
    scan();
  }
  last_bad_crc_open_ = false;
}

// ---- TG firmware model ---------------------------------------------------------------------------------------

std::uint32_t trigger_unit_clock_us(std::chrono::nanoseconds t, std::chrono::nanoseconds clock_zero) noexcept {
  const auto us = std::chrono::floor<std::chrono::microseconds>(t - clock_zero).count();
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(us) & 0xFFFFFFFFU);
}

TriggerUnitModel::TriggerUnitModel(TriggerUnitConfig config)
    : config_(config), generator_(config.generator), clock_zero_(config.clock_zero), counter_(config.first_counter) {}

void TriggerUnitModel::restart(std::chrono::nanoseconds now) {
  generator_ = TriggerGenerator(config_.generator);
  clock_zero_ = now;
  counter_ = 0;
  restart_pending_ = true;
  stops_seen_ = 0;
  have_revolution_ = current_has_pulse_ = next_has_pulse_ = false;
}

void TriggerUnitModel::on_pulse(std::chrono::nanoseconds t) {
  const TriggerCounters before = generator_.counters();
  generator_.on_pulse(t);
  const TriggerCounters& after = generator_.counters();
  // A pulse for the revolution already started by extrapolation (late; it may or may not re-anchor it) ...
  if (after.pulses_late > before.pulses_late) {
    current_has_pulse_ = true;
  } else if (after.pulses_outlier > before.pulses_outlier) {
    // ... or a displaced pulse for the next revolution, which will be timed from the prediction.
    next_has_pulse_ = true;
  }
}

std::optional<FiredTrigger> TriggerUnitModel::poll(std::chrono::nanoseconds now) {
  const std::optional<Trigger> trig = generator_.poll(now);
  if (!trig) return std::nullopt;
  if (!have_revolution_ || trig->revolution != revolution_) {
    // A new revolution: it has its pulse if it was started by one, or if a displaced one came for it.
    current_has_pulse_ = !trig->extrapolated || next_has_pulse_;
    next_has_pulse_ = false;
    revolution_ = trig->revolution;
    have_revolution_ = true;
  }
  FiredTrigger out{*trig, {}};
  TriggerReport& r = out.report;
  r.revolution = trig->revolution;
  r.k = static_cast<std::uint8_t>(trig->k);
  r.triggers_per_rev = static_cast<std::uint8_t>(generator_.config().triggers_per_rev);
  r.counter = counter_++;
  r.time_us = trigger_unit_clock_us(trig->time, clock_zero_);
  const double rate = generator_.predicted_rate_rad_s();
  const double period_us = rate > 0.0 ? 2.0 * std::numbers::pi / rate * 1e6 : 0.0;
  r.period_us = static_cast<std::uint32_t>(std::clamp(std::llround(period_us), 0LL, 0xFFFFFFFFLL));
  r.flags = 0;
  if (trig->extrapolated) r.flags |= kTriggerFlagExtrapolated;
  if (trig->extrapolated && !current_has_pulse_) r.flags |= kTriggerFlagPulseLost;
  if (restart_pending_) r.flags |= kTriggerFlagRestart;
  if (generator_.counters().stops > stops_seen_) r.flags |= kTriggerFlagResumed;
  restart_pending_ = false;
  stops_seen_ = generator_.counters().stops;
  return out;
}

}  // namespace rsms::acquisition
