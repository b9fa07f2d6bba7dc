#include "tools/view/decimation.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace rsms::view {

namespace ss = rsms::sample_status;

bool is_usable(SampleStatus status) { return status == ss::VALID || status == ss::RECOVERED || status == ss::DEGRADED; }

namespace {

// Severity of a usable status for marking: a decimated point shows the worst its bucket held.
int mark_rank(SampleStatus status) {
  switch (status) {
    case ss::DEGRADED:
      return 2;
    case ss::RECOVERED:
      return 1;
    default:
      return 0;
  }
}

std::int64_t bucket_of(std::int64_t t_ns, std::int64_t bucket_ns) {
  // Floor division, so that buckets stay [m W, (m + 1) W) for negative times too.
  const std::int64_t q = t_ns / bucket_ns;
  return (t_ns % bucket_ns != 0 && t_ns < 0) ? q - 1 : q;
}

ViewPoint gap_at(const ViewSample& s, std::uint32_t represents) {
  ViewPoint p{s, represents};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.sample.lag_deg = p.sample.flap_deg = p.sample.pitch_deg = nan;
  return p;
}

void decimate_bucket(std::span<const ViewSample> bucket, std::vector<ViewPoint>& out) {
  if (bucket.size() <= 2) {
    for (const ViewSample& s : bucket) out.push_back(is_usable(s.status) ? ViewPoint{s, 1} : gap_at(s, 1));
    return;
  }
  const ViewSample* first_usable = nullptr;
  const ViewSample* last_usable = nullptr;
  const ViewSample* first_unusable = nullptr;
  std::uint32_t usable = 0, unusable = 0;
  ViewSample lo, hi;
  SampleStatus worst = ss::VALID;
  for (const ViewSample& s : bucket) {
    if (!is_usable(s.status)) {
      if (first_unusable == nullptr) first_unusable = &s;
      ++unusable;
      continue;
    }
    if (first_usable == nullptr) {
      first_usable = &s;
      lo = hi = s;
    }
    last_usable = &s;
    ++usable;
    lo.lag_deg = std::min(lo.lag_deg, s.lag_deg);
    lo.flap_deg = std::min(lo.flap_deg, s.flap_deg);
    lo.pitch_deg = std::min(lo.pitch_deg, s.pitch_deg);
    hi.lag_deg = std::max(hi.lag_deg, s.lag_deg);
    hi.flap_deg = std::max(hi.flap_deg, s.flap_deg);
    hi.pitch_deg = std::max(hi.pitch_deg, s.pitch_deg);
    if (mark_rank(s.status) > mark_rank(worst)) worst = s.status;
  }
  std::vector<ViewPoint> points;
  if (first_usable != nullptr) {
    ViewSample min_point = *first_usable;
    min_point.lag_deg = lo.lag_deg;
    min_point.flap_deg = lo.flap_deg;
    min_point.pitch_deg = lo.pitch_deg;
    min_point.status = worst;
    if (usable == 1) {
      points.push_back({min_point, 1});
    } else {
      ViewSample max_point = *last_usable;
      max_point.lag_deg = hi.lag_deg;
      max_point.flap_deg = hi.flap_deg;
      max_point.pitch_deg = hi.pitch_deg;
      max_point.status = worst;
      // The bucket's samples are split between its two points: the first stands for the odd one.
      points.push_back({min_point, usable - usable / 2});
      points.push_back({max_point, usable / 2});
    }
  }
  if (first_unusable != nullptr) points.push_back(gap_at(*first_unusable, unusable));
  std::stable_sort(points.begin(), points.end(), [](const ViewPoint& a, const ViewPoint& b) {
    return a.sample.trigger_time_ns < b.sample.trigger_time_ns;
  });
  out.insert(out.end(), points.begin(), points.end());
}

}  // namespace

std::vector<ViewPoint> decimate(std::span<const ViewSample> samples, std::int64_t bucket_ns) {
  if (bucket_ns <= 0) throw std::invalid_argument("decimate: bucket width must be positive");
  std::vector<ViewPoint> out;
  std::size_t begin = 0;
  while (begin < samples.size()) {
    const std::int64_t bucket = bucket_of(samples[begin].trigger_time_ns, bucket_ns);
    std::size_t end = begin + 1;
    while (end < samples.size() && bucket_of(samples[end].trigger_time_ns, bucket_ns) == bucket) ++end;
    decimate_bucket(samples.subspan(begin, end - begin), out);
    begin = end;
  }
  return out;
}

}  // namespace rsms::view
