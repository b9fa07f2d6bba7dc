#include "components/estimation/estimation_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace rsms::estimation {

namespace ss = rsms::sample_status;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Angles, translation and sigma of a sample without a trustworthy pose: NaN, never a number that could be
// read as a measurement.
void set_no_measurement(rsms::BladeState& s) {
  s.lag_deg(kNaN);
  s.flap_deg(kNaN);
  s.pitch_deg(kNaN);
  s.t_mm({kNaN, kNaN, kNaN});
  s.sigma_lag_deg(kNaN);
  s.sigma_flap_deg(kNaN);
  s.sigma_pitch_deg(kNaN);
}

void set_measurement(rsms::BladeState& s, const BladeAngles& a, const Eigen::Vector3d& t_mm, const AngleSigma& sigma) {
  s.lag_deg(a.lag_deg);
  s.flap_deg(a.flap_deg);
  s.pitch_deg(a.pitch_deg);
  s.t_mm({t_mm.x(), t_mm.y(), t_mm.z()});
  s.sigma_lag_deg(sigma.lag_deg);
  s.sigma_flap_deg(sigma.flap_deg);
  s.sigma_pitch_deg(sigma.pitch_deg);
}

void to_blobs(const rsms::CameraCentroids& camera, std::vector<Blob>& out) {
  out.clear();
  for (const rsms::Blob& b : camera.blobs()) {
    out.push_back(Blob{Eigen::Vector2d(b.x_px(), b.y_px()), b.area_px()});
  }
}

ss::SampleStatus to_wire(SampleStatus status) {
  switch (status) {
    case SampleStatus::kValid:
      return ss::VALID;
    case SampleStatus::kRecovered:
      return ss::RECOVERED;
    case SampleStatus::kDegraded:
      return ss::DEGRADED;
    case SampleStatus::kInvalid:
      return ss::INVALID;
    case SampleStatus::kMissing:
      return ss::MISSING;
  }
  return ss::INVALID;
}

bool usable(ss::SampleStatus status) {
  return status == ss::VALID || status == ss::RECOVERED || status == ss::DEGRADED;
}

void fill(rsms::AngleHarmonics& out, const AngleHarmonicsFit& fit) {
  out.mean_deg(fit.mean_deg);
  out.cos_deg(std::vector<double>(fit.cos_deg.begin(), fit.cos_deg.begin() + fit.harmonic_count));
  out.sin_deg(std::vector<double>(fit.sin_deg.begin(), fit.sin_deg.begin() + fit.harmonic_count));
}

}  // namespace

EstimationStage::EstimationStage(SampleEstimator estimator, int triggers_per_rev, const MonocularParameters& monocular)
    : estimator_(std::move(estimator)),
      monocular_(estimator_.model(), estimator_.target(), estimator_.parameters(), monocular),
      triggers_per_rev_(triggers_per_rev) {
  if (triggers_per_rev < 3) throw std::invalid_argument("triggers per revolution must be >= 3");
}

void EstimationStage::count(ss::SampleStatus status) {
  ++counters_.triggers;
  switch (status) {
    case ss::VALID:
      ++counters_.valid;
      break;
    case ss::RECOVERED:
      ++counters_.recovered;
      break;
    case ss::DEGRADED:
      ++counters_.degraded;
      break;
    case ss::INVALID:
      ++counters_.invalid;
      break;
    case ss::MISSING:
      ++counters_.missing;
      break;
  }
}

EstimationStage::Output EstimationStage::process(const rsms::StereoCentroids& in, std::int64_t host_time_ns) {
  Output out;
  rsms::BladeState& s = out.state;
  s.blade_id(in.blade_id());
  s.seq_no(in.seq_no());
  s.revolution(in.revolution());
  s.k(in.k());
  s.azimuth_deg(in.azimuth_deg());
  s.trigger_time_ns(in.trigger_time_ns());
  s.trigger_extrapolated(in.trigger_extrapolated());
  s.dropped_disk(' ');

  const bool left_only = !in.complete() && in.left().received() && !in.right().received();
  const bool right_only = !in.complete() && in.right().received() && !in.left().received();
  if (left_only || right_only) {
    // One camera lost: the monocular pose from the other (DEGRADED), or INVALID when it cannot be trusted.
    const rsms::CameraCentroids& camera = left_only ? in.left() : in.right();
    to_blobs(camera, left_);  // the buffer of either camera (reused: no allocation once warm)
    const MonocularEstimate e =
        monocular_.estimate(left_only ? CameraSide::kLeft : CameraSide::kRight, left_,
                            in.reason().size() == 0 ? std::string_view("no frame from the other camera")
                                                    : std::string_view(in.reason().c_str(), in.reason().size()));
    s.status(to_wire(e.status));
    s.reason(e.reason_text.data());
    s.disks_used(static_cast<std::uint8_t>(e.disks_used));
    if (e.status == SampleStatus::kDegraded) {
      set_measurement(s, e.angles, e.t_mm, e.sigma);
      s.residual_mm(e.residual_mm);
    } else {
      set_no_measurement(s);
      s.residual_mm(kNaN);
    }
  } else if (!in.complete()) {
    // No frames, no angles.
    s.status(ss::MISSING);
    s.reason(in.reason().size() == 0 ? std::string("no stereo frame pair for this trigger") : in.reason().to_string());
    set_no_measurement(s);
    s.residual_mm(kNaN);
    s.disks_used(0);
  } else {
    to_blobs(in.left(), left_);
    to_blobs(in.right(), right_);
    const SampleEstimate e = estimator_.estimate(left_, right_);
    s.status(to_wire(e.status));
    s.reason(e.reason);
    s.disks_used(static_cast<std::uint8_t>(e.disks_used));
    s.dropped_disk(e.dropped == '\0' ? ' ' : e.dropped);
    if (e.status == SampleStatus::kInvalid) {
      set_no_measurement(s);
    } else {
      set_measurement(s, e.angles, e.t_mm, e.sigma);
    }
    s.residual_mm(e.residual_mm);
  }
  s.host_latency_ns(in.frame_bytes_time_ns() > 0 ? host_time_ns - in.frame_bytes_time_ns() : 0);
  count(s.status());

  // A record of a revolution already closed comes after a later trigger's when it waited for a camera's timeout
  // and the later trigger completed first (a camera lost or coming back). It is counted and published, but too
  // late for that revolution's harmonics: it must not open the revolution again.
  // Only a record a few triggers late is that (within two revolutions of the latest trigger): a restarted
  // acquisition, counting from 0 again, is a new run, not a late record.
  const bool late = closed_ && closed_->blade_id == in.blade_id() && in.revolution() <= closed_->revolution &&
                    in.seq_no() < latest_seq_no_ &&
                    latest_seq_no_ - in.seq_no() <= 2 * static_cast<std::uint64_t>(triggers_per_rev_);
  latest_seq_no_ = std::max(latest_seq_no_, in.seq_no());
  if (late) return out;

  // Revolution bookkeeping: a later revolution (or another blade) closes the open one first.
  if (open_ && (open_->revolution != in.revolution() || open_->blade_id != in.blade_id())) {
    out.harmonics = close(*open_);
    open_.reset();
  }
  if (!open_) {
    open_ =
        OpenRevolution{in.blade_id(), in.revolution(), {}, in.trigger_time_ns(), in.trigger_time_ns(), in.k(), in.k()};
  }
  open_->last_time_ns = in.trigger_time_ns();
  open_->last_k = in.k();
  if (usable(s.status())) {
    open_->usable.push_back(
        AzimuthSample{in.azimuth_deg() * std::numbers::pi / 180.0, {s.lag_deg(), s.flap_deg(), s.pitch_deg()}});
  }
  if (in.k() + 1 >= triggers_per_rev_) {
    // A revolution closed by its last trigger cannot also have been closed above.
    out.harmonics = close(*open_);
    open_.reset();
  }
  return out;
}

std::optional<rsms::RotorHarmonics> EstimationStage::flush() {
  if (!open_) return std::nullopt;
  auto h = close(*open_);
  open_.reset();
  return h;
}

rsms::RotorHarmonics EstimationStage::close(const OpenRevolution& rev) {
  closed_ = ClosedRevolution{rev.blade_id, rev.revolution};
  const RevolutionHarmonics r = analyze_revolution(rev.usable, triggers_per_rev_);
  rsms::RotorHarmonics h;
  h.blade_id(rev.blade_id);
  h.revolution(rev.revolution);
  // The period from the trigger times of this revolution (triggers are spaced T/N).
  const double period_ns = rev.last_k > rev.first_k
                               ? static_cast<double>(rev.last_time_ns - rev.first_time_ns) /
                                     static_cast<double>(rev.last_k - rev.first_k) * triggers_per_rev_
                               : 0.0;
  h.rpm(period_ns > 0 ? 60e9 / period_ns : kNaN);
  h.revolution_start_ns(rev.first_time_ns -
                        static_cast<std::int64_t>(period_ns * rev.first_k / static_cast<double>(triggers_per_rev_)));
  h.samples_expected(static_cast<std::uint16_t>(r.samples_expected));
  h.samples_used(static_cast<std::uint16_t>(r.samples_used));
  h.determined(r.determined);
  h.samples_missing(r.samples_missing);
  fill(h.lag(), r.lag);
  fill(h.flap(), r.flap);
  fill(h.pitch(), r.pitch);
  h.tpp_longitudinal_tilt_deg(r.determined ? r.tpp_longitudinal_tilt_deg : kNaN);
  h.tpp_lateral_tilt_deg(r.determined ? r.tpp_lateral_tilt_deg : kNaN);
  ++counters_.harmonics_published;
  if (!r.determined) ++counters_.harmonics_undetermined;
  return h;
}

}  // namespace rsms::estimation
