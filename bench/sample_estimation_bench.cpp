// Full per-sample estimation against an OpenCV-only peer (issue 3 Numbers): SampleEstimator::estimate
// (area selection, splitting-line matching of both images, undistort + linear triangulation of 8 pairs, SVD
// fit, acceptance checks, 1-sigma propagation) on the centroids of the paper's Table 3 (pattern C, virtual
// rig, 0.05 px noise), cycling through the 40 cases; the peer is cv::undistortPoints + cv::triangulatePoints
// + a Kabsch fit with cv::SVD on the same centroids with the true labels (no matching, no checks, no sigma:
// the peer is given the easier job). Recovery: the same cases with one disk displaced/extra (spurious) or
// removed (missing). Disk matching alone: the splitting line vs the paper's earlier methods, per image. Run:
//   build-*/bench/rsms_sample_estimation_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The medians and the ratio estimator/peer are printed at the end. Budget: estimate <= 5 us, recovery <= 50 us.
// The monocular (DEGRADED) estimate of one image beside cv::solvePnP: see run_monocular below.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/monocular_estimator.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "simulation/accuracy_campaign.hpp"

namespace {

using namespace rsms;

struct Frames {
  simulation::VirtualInstallation rig = simulation::default_virtual_installation();
  estimation::TargetModel target = simulation::target_for(rig, estimation::Pattern::C);
  estimation::SampleEstimator estimator{rig.stereo, target};
  estimation::MonocularEstimator monocular{rig.stereo, target};
  std::vector<simulation::SimulatedSample> clean, spurious, missing;
  Frames() {
    const simulation::CentroidProjector proj(rig.stereo, target);
    for (const auto& p : simulation::table3_poses()) {
      const auto R = simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg);
      simulation::ProjectionOptions o;
      o.noise_sigma_px = simulation::kDefaultCentroidNoisePx;
      o.seed = 1000 + static_cast<std::uint64_t>(p.case_number);
      clean.push_back(proj.project(R, Eigen::Vector3d::Zero(), o));
      o.fault = simulation::BlobFault::kSpurious;
      spurious.push_back(proj.project(R, Eigen::Vector3d::Zero(), o));
      o.fault = simulation::BlobFault::kMissing;
      missing.push_back(proj.project(R, Eigen::Vector3d::Zero(), o));
    }
  }
};

const Frames& frames() {
  static const Frames f;
  return f;
}

void run_estimator(benchmark::State& state, const std::vector<simulation::SimulatedSample>& samples,
                   estimation::SampleStatus expected) {
  const auto& est = frames().estimator;
  std::size_t i = 0, unexpected = 0;
  for (auto _ : state) {
    const auto& s = samples[i];
    const estimation::SampleEstimate e = est.estimate(s.left.blobs, s.right.blobs);
    unexpected += e.status != expected ? 1 : 0;
    benchmark::DoNotOptimize(e);
    i = i + 1 == samples.size() ? 0 : i + 1;
  }
  if (unexpected > 0) state.SkipWithError("a sample did not come out with the expected status");
}

void BM_SampleEstimate_Rsms(benchmark::State& state) {
  run_estimator(state, frames().clean, estimation::SampleStatus::kValid);
}
BENCHMARK(BM_SampleEstimate_Rsms);

void BM_Recovery_Spurious(benchmark::State& state) {
  run_estimator(state, frames().spurious, estimation::SampleStatus::kRecovered);
}
BENCHMARK(BM_Recovery_Spurious);

void BM_Recovery_Missing(benchmark::State& state) {
  run_estimator(state, frames().missing, estimation::SampleStatus::kRecovered);
}
BENCHMARK(BM_Recovery_Missing);

// Disk matching alone (paper §3.2), per image of 8 blobs, left images of the 40 cases: the splitting line
// against the paper's earlier methods behind the same function (which mislabel some cases; their time is
// the peer's, not a claim that they would do).
void run_matcher(benchmark::State& state, estimation::MatchingMethod method) {
  const Frames& f = frames();
  const estimation::MatchingLayout layout = estimation::make_matching_layout(f.rig.stereo, f.target);
  std::vector<std::vector<Eigen::Vector2d>> images;
  for (const auto& s : f.clean) {
    std::vector<Eigen::Vector2d> uv;
    for (const auto& b : s.left.blobs) uv.push_back(b.uv);
    images.push_back(std::move(uv));
  }
  std::size_t i = 0, failed = 0;
  for (auto _ : state) {
    const auto labels = estimation::match_disks(images[i], layout.left, method);
    failed += labels ? 0 : 1;
    benchmark::DoNotOptimize(labels);
    i = i + 1 == images.size() ? 0 : i + 1;
  }
  benchmark::DoNotOptimize(failed);
}

void BM_MatchDisks_SplittingLine(benchmark::State& state) {
  run_matcher(state, estimation::MatchingMethod::kSplittingLine);
}
BENCHMARK(BM_MatchDisks_SplittingLine);

void BM_MatchDisks_HorizontalSpacing(benchmark::State& state) {
  run_matcher(state, estimation::MatchingMethod::kHorizontalSpacing);
}
BENCHMARK(BM_MatchDisks_HorizontalSpacing);

void BM_MatchDisks_LineFit(benchmark::State& state) { run_matcher(state, estimation::MatchingMethod::kLineFit); }
BENCHMARK(BM_MatchDisks_LineFit);

// The OpenCV-only peer: undistort, triangulate, move to the hub frame, Kabsch with cv::SVD, read the angles.
void BM_SampleEstimate_OpenCvPeer(benchmark::State& state) {
  const Frames& f = frames();
  const auto& m = f.rig.stereo;
  cv::Mat KL(3, 3, CV_64F), KR(3, 3, CV_64F), DL(1, 5, CV_64F), DR(1, 5, CV_64F), P2(3, 4, CV_64F), H(4, 4, CV_64F);
  const Eigen::Matrix4d right_T_left = m.left_T_right.inverse().matrix(), hub_T_left = m.hub_T_left.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) KL.at<double>(r, c) = m.left.K(r, c), KR.at<double>(r, c) = m.right.K(r, c);
    for (int c = 0; c < 4; ++c) P2.at<double>(r, c) = right_T_left(r, c);
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) H.at<double>(r, c) = hub_T_left(r, c);
  for (int i = 0; i < 5; ++i) DL.at<double>(0, i) = m.left.D(i), DR.at<double>(0, i) = m.right.D(i);
  const cv::Mat P1 = cv::Mat::eye(3, 4, CV_64F);
  // Blobs in true-label order (the peer does no matching).
  struct Labelled {
    std::vector<cv::Point2d> l, r;
  };
  std::vector<Labelled> labelled;
  for (const auto& s : f.clean) {
    Labelled x{std::vector<cv::Point2d>(8), std::vector<cv::Point2d>(8)};
    for (std::size_t b = 0; b < 8; ++b) {
      x.l[static_cast<std::size_t>(s.left.disk_of_blob[b])] = {s.left.blobs[b].uv.x(), s.left.blobs[b].uv.y()};
      x.r[static_cast<std::size_t>(s.right.disk_of_blob[b])] = {s.right.blobs[b].uv.x(), s.right.blobs[b].uv.y()};
    }
    labelled.push_back(std::move(x));
  }
  cv::Mat P0(3, 8, CV_64F);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) P0.at<double>(k, i) = f.target.p_f0_hub[static_cast<std::size_t>(i)](k);
  std::size_t i = 0;
  std::vector<cv::Point2d> nl, nr;
  cv::Mat X4, w, u, vt;
  for (auto _ : state) {
    const auto& s = labelled[i];
    cv::undistortPoints(s.l, nl, KL, DL);
    cv::undistortPoints(s.r, nr, KR, DR);
    cv::triangulatePoints(P1, P2, nl, nr, X4);
    cv::Mat Xh = H * X4;  // 4x8, hub frame (homogeneous)
    cv::Mat Y(3, 8, CV_64F);
    for (int c = 0; c < 8; ++c)
      for (int k = 0; k < 3; ++k) Y.at<double>(k, c) = Xh.at<double>(k, c) / Xh.at<double>(3, c);
    cv::Mat mx, my;
    cv::reduce(P0, mx, 1, cv::REDUCE_AVG);
    cv::reduce(Y, my, 1, cv::REDUCE_AVG);
    const cv::Mat Hc = (P0 - cv::repeat(mx, 1, 8)) * (Y - cv::repeat(my, 1, 8)).t();
    cv::SVD::compute(Hc, w, u, vt);
    cv::Mat R = vt.t() * u.t();
    if (cv::determinant(R) < 0) {
      cv::Mat d = cv::Mat::eye(3, 3, CV_64F);
      d.at<double>(2, 2) = -1;
      R = vt.t() * d * u.t();
    }
    const double flap = std::asin(-R.at<double>(2, 0));
    const double lag = std::atan2(R.at<double>(1, 0), R.at<double>(0, 0));
    const double pitch = std::atan2(R.at<double>(2, 1), R.at<double>(2, 2));
    benchmark::DoNotOptimize(flap + lag + pitch);
    i = i + 1 == labelled.size() ? 0 : i + 1;
  }
}
BENCHMARK(BM_SampleEstimate_OpenCvPeer);

// The DEGRADED mode (one camera lost, issue 7 item 5): MonocularEstimator::estimate on one image of the same
// clean samples (area selection, splitting line, Levenberg-Marquardt PnP in the hub frame, gates, 1-sigma),
// beside the stereo estimate of the same samples; the peer is cv::solvePnP (its default iterative method) on
// the same pixels with the true labels (no matching, no checks, no sigma).
void run_monocular(benchmark::State& state, estimation::CameraSide side) {
  const Frames& f = frames();
  std::size_t i = 0, unexpected = 0;
  for (auto _ : state) {
    const auto& s = f.clean[i];
    const auto e = f.monocular.estimate(side, side == estimation::CameraSide::kLeft ? s.left.blobs : s.right.blobs,
                                        "right: no frame within the timeout");
    unexpected += e.status != estimation::SampleStatus::kDegraded ? 1 : 0;
    benchmark::DoNotOptimize(e);
    i = i + 1 == f.clean.size() ? 0 : i + 1;
  }
  if (unexpected > 0) state.SkipWithError("a sample did not come out DEGRADED");
}

void BM_MonocularEstimate_Left(benchmark::State& state) { run_monocular(state, estimation::CameraSide::kLeft); }
BENCHMARK(BM_MonocularEstimate_Left);

void BM_MonocularEstimate_Right(benchmark::State& state) { run_monocular(state, estimation::CameraSide::kRight); }
BENCHMARK(BM_MonocularEstimate_Right);

void BM_MonocularEstimate_OpenCvSolvePnP(benchmark::State& state) {
  const Frames& f = frames();
  const auto& cam = f.rig.stereo.left;
  cv::Matx33d K;
  cv::Matx<double, 1, 5> D;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = cam.K(r, c);
  for (int k = 0; k < 5; ++k) D(0, k) = cam.D(k);
  std::vector<cv::Point3d> object(8);
  for (std::size_t d = 0; d < 8; ++d) {
    const auto& p = f.target.p_f0_hub[d];
    object[d] = {p.x(), p.y(), p.z()};
  }
  std::vector<std::vector<cv::Point2d>> images;
  for (const auto& s : f.clean) {
    std::vector<cv::Point2d> uv(8);
    for (std::size_t b = 0; b < 8; ++b) {
      uv[static_cast<std::size_t>(s.left.disk_of_blob[b])] = {s.left.blobs[b].uv.x(), s.left.blobs[b].uv.y()};
    }
    images.push_back(std::move(uv));
  }
  std::size_t i = 0;
  cv::Mat rvec, tvec;
  for (auto _ : state) {
    const bool ok = cv::solvePnP(object, images[i], K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    benchmark::DoNotOptimize(ok);
    i = i + 1 == images.size() ? 0 : i + 1;
  }
}
BENCHMARK(BM_MonocularEstimate_OpenCvSolvePnP);

// Console output as usual, plus the medians (or the single run's time) and the ratio at the end.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && r.repetitions <= 1)) {
        us_[r.run_name.function_name] =
            r.GetAdjustedCPUTime() * 1e-3;  // CPU time (one core; the machine is shared), ns -> us
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    auto get = [&](const char* name) { return us_.count(name) != 0 ? us_[name] : 0.0; };
    const double rsms = get("BM_SampleEstimate_Rsms"), peer = get("BM_SampleEstimate_OpenCvPeer");
    std::printf(
        "\nmedian CPU time per sample: rsms estimate %.2f us (budget 5), OpenCV peer %.2f us, ratio peer/rsms %.1f\n",
        rsms, peer, rsms > 0 ? peer / rsms : 0.0);
    std::printf("recovery: spurious %.2f us, missing %.2f us (budget 50)\n", get("BM_Recovery_Spurious"),
                get("BM_Recovery_Missing"));
    std::printf("monocular (DEGRADED): left %.2f us, right %.2f us, cv::solvePnP peer %.2f us\n",
                get("BM_MonocularEstimate_Left"), get("BM_MonocularEstimate_Right"),
                get("BM_MonocularEstimate_OpenCvSolvePnP"));
  }

 private:
  std::map<std::string, double> us_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
