#include "components/estimation/outlier_recovery.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "components/estimation/blob_selection.hpp"
#include "components/estimation/lens_model.hpp"
#include "components/estimation/planar_pose.hpp"

namespace rsms::estimation {
namespace {

constexpr std::size_t kN = kDiskCount;

// Whether an assignment uses disk i: a blob for it in both images. Every assignment recovery builds drops a disk
// from both images together, so the right image's half decides nothing alone; it is kept as the definition (a
// disk without a pair is not a point) and asked here only, once for every reader.
bool uses(const DiskAssignment& a, std::size_t i) { return a.left[i] >= 0 && a.right[i] >= 0; }

int count_used(const DiskAssignment& a) {
  int n = 0;
  for (std::size_t i = 0; i < kN; ++i) n += uses(a, i) ? 1 : 0;
  return n;
}

bool angles_agree(const BladeAngles& a, const BladeAngles& b, double tol_deg) {
  return std::abs(a.lag_deg - b.lag_deg) <= tol_deg && std::abs(a.flap_deg - b.flap_deg) <= tol_deg &&
         std::abs(a.pitch_deg - b.pitch_deg) <= tol_deg;
}

bool plausible(const BladeAngles& a, double max_abs_deg) {
  return std::abs(a.lag_deg) <= max_abs_deg && std::abs(a.flap_deg) <= max_abs_deg &&
         std::abs(a.pitch_deg) <= max_abs_deg;
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

// Every hypothesis pairs some left blob with some right blob per disk, and the hypotheses of one sample share
// most of their pairs (stage B's subsets differ by one blob). Triangulating a pair is the costly part of
// verifying a hypothesis, so each (left blob, right blob) pair is triangulated once per sample, on first use,
// and reused, from blobs undistorted once per sample: triangulate_undistorted is deterministic and gives what
// triangulate_point gives, so the points (and every fit) are bit for bit those of a fresh triangulation. Two
// allocations per sample, none per hypothesis.
class PairTriangulations {
 public:
  PairTriangulations(const StereoModel& model, const UndistortedBlobs& left, const UndistortedBlobs& right,
                     TriangulationMethod method)
      : model_(model), left_(left), right_(right), method_(method), slot_(left.uv.size() * right.uv.size(), -1) {
    points_.reserve(slot_.size());
  }

  const TriangulatedPoint& get(int l, int r) {
    const auto li = static_cast<std::size_t>(l), ri = static_cast<std::size_t>(r);
    int& slot = slot_[li * right_.uv.size() + ri];
    if (slot < 0) {
      slot = static_cast<int>(points_.size());
      points_.push_back(
          triangulate_undistorted(model_, left_.uv[li], left_.n[li], right_.uv[ri], right_.n[ri], method_));
    }
    return points_[static_cast<std::size_t>(slot)];
  }

 private:
  const StereoModel& model_;
  const UndistortedBlobs& left_;
  const UndistortedBlobs& right_;
  TriangulationMethod method_;
  std::vector<int> slot_;                  // index into points_ per (l, r), -1 until triangulated
  std::vector<TriangulatedPoint> points_;  // never reallocates (reserved for every pair)
};

// The points of an assignment (the disks with a blob in both images whose pair triangulates, in disk order),
// the triangulation of pair (l, r) supplied by point_of(l, r), so that recovery can take the pairs from its
// cache. No fit.
template <typename PointOf>
SolvedAssignment gather_points(const TargetModel& target, const DiskAssignment& assignment, PointOf&& point_of) {
  SolvedAssignment s;
  s.assignment = assignment;
  for (std::size_t i = 0; i < kN; ++i) {
    if (!uses(assignment, i)) continue;
    const TriangulatedPoint& tp = point_of(assignment.left[i], assignment.right[i]);
    if (!tp.valid) continue;
    const auto k = static_cast<std::size_t>(s.count++);
    s.points[k] = tp;
    s.p_f0[k] = target.p_f0_hub[i];
    s.disk[k] = static_cast<int>(i);
  }
  return s;
}

// The body of solve_assignment: the points and their fit.
template <typename PointOf>
SolvedAssignment solve_with(const TargetModel& target, const DiskAssignment& assignment, PointOf&& point_of) {
  SolvedAssignment s = gather_points(target, assignment, point_of);
  const auto n = static_cast<std::size_t>(s.count);
  std::array<Eigen::Vector3d, kN> p_hub{};
  for (std::size_t k = 0; k < n; ++k) p_hub[k] = s.points[k].p_hub;
  if (n >= 3) s.fit = fit_attitude_svd(std::span(s.p_f0.data(), n), std::span(p_hub.data(), n));
  return s;
}

// What the decision needs of a hypothesis: its disks and its fit. The points' Jacobians (for the sigma) are
// not kept: only the winner's are needed, and recover_sample gathers the winner's points again from the cache
// (gather_points) beside its fit. The fit itself is made only when the decision needs it:
// residual_bound_mm bounds the residual from below, from the points alone, and decide() proves most
// hypotheses irrelevant with it (a displaced or extra blob among the disks misfits by millimetres).
struct Hypothesis {
  DiskAssignment assignment;
  int count = 0;                   // disks whose pair triangulates (the points of the fit)
  double residual_bound_mm = 0.0;  // fit.rms_residual_mm >= this, whatever the fit
  bool fitted = false;
  AttitudeFit fit;  // meaningful when fitted
};

// Whether a hypothesis takes part in the decision: fitted, with a valid fit of at least min_disks points. Only
// hypotheses of min_disks points are fitted and the SVD fit of so many target disks is valid, so the last two
// are guards of the definition; asked here only, for every pass of decide and decide_fitted.
bool competes(const Hypothesis& h, const RecoveryParameters& p) {
  return h.fitted && h.fit.valid && h.count >= p.min_disks;
}

// Distances between the target's disks, mm: rigid motions keep them, which bounds the residual of any fit.
using DiskDistances = std::array<std::array<double, kN>, kN>;

DiskDistances disk_distances(const TargetModel& target) {
  DiskDistances d{};
  for (std::size_t i = 0; i < kN; ++i)
    for (std::size_t j = 0; j < kN; ++j) d[i][j] = (target.p_f0_hub[i] - target.p_f0_hub[j]).norm();
  return d;
}

// The points of a hypothesis, in solve_with's order: the disks that have a blob in both images and whose pair
// triangulates.
struct HypothesisPoints {
  std::array<Eigen::Vector3d, kN> p_hub{}, p_f0{};
  std::array<std::size_t, kN> disk{};
  std::size_t n = 0;
};

template <typename PointOf>
HypothesisPoints points_of(const TargetModel& target, const DiskAssignment& assignment, PointOf&& point_of) {
  HypothesisPoints h;
  for (std::size_t i = 0; i < kN; ++i) {
    if (!uses(assignment, i)) continue;
    const TriangulatedPoint& tp = point_of(assignment.left[i], assignment.right[i]);
    if (!tp.valid) continue;
    h.p_hub[h.n] = tp.p_hub;
    h.p_f0[h.n] = target.p_f0_hub[i];
    h.disk[h.n++] = i;
  }
  return h;
}

// Lower bound on the RMS residual of every rigid fit of the points. With e_i = R p_f0_i + t - p_i for any
// rotation R: |e_i - e_j| >= | |p_f0_i - p_f0_j| - |p_i - p_j| | =: delta_ij, and
// sum_{i<j} |e_i - e_j|^2 = n sum |e_i|^2 - |sum e_i|^2 <= n sum |e_i|^2, so
// RMS^2 = sum |e_i|^2 / n >= sum_{i<j} delta_ij^2 / n^2. Lowered by far more than the rounding of either side
// (the fit's R is orthonormal to ~1e-15), so that it is a bound on the residual fit_attitude_svd computes.
double residual_lower_bound_mm(const HypothesisPoints& h, const DiskDistances& model) {
  if (h.n < 2) return 0.0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < h.n; ++i) {
    for (std::size_t j = i + 1; j < h.n; ++j) {
      const double delta = model[h.disk[i]][h.disk[j]] - (h.p_hub[i] - h.p_hub[j]).norm();
      sum_sq += delta * delta;
    }
  }
  const double bound = std::sqrt(sum_sq) / static_cast<double>(h.n);
  return std::max(0.0, bound * (1.0 - 1e-9) - 1e-9);
}

template <typename PointOf>
Hypothesis make_hypothesis(const TargetModel& target, const DiskDistances& model, const DiskAssignment& assignment,
                           PointOf&& point_of) {
  Hypothesis h;
  h.assignment = assignment;
  const HypothesisPoints pts = points_of(target, assignment, point_of);
  h.count = static_cast<int>(pts.n);
  h.residual_bound_mm = residual_lower_bound_mm(pts, model);
  return h;
}

// solve_with's fit: the same points in the same order into the same fit_attitude_svd.
template <typename PointOf>
void fit_hypothesis(const TargetModel& target, Hypothesis& h, PointOf&& point_of) {
  if (h.fitted) return;
  h.fitted = true;
  const HypothesisPoints pts = points_of(target, h.assignment, point_of);
  if (pts.n >= 3) h.fit = fit_attitude_svd(std::span(pts.p_f0.data(), pts.n), std::span(pts.p_hub.data(), pts.n));
}

// Largest distance of the middle disks of a target column from the line through its end disks, mm.
double column_bow_mm(const TargetModel& target, std::size_t first) {
  const Eigen::Vector3d& a = target.p_f0_hub[first];
  const Eigen::Vector3d axis = (target.p_f0_hub[first + kRowsPerColumn - 1] - a).normalized();
  double bow = 0.0;
  for (std::size_t r = 1; r + 1 < kRowsPerColumn; ++r) {
    bow = std::max(bow, (target.p_f0_hub[first + r] - a).cross(axis).norm());
  }
  return bow;
}

// A cheap proof that predict_other_image would reject this labelling, to skip cv::solvePnP (most of the cost
// of recovery) where its answer is known. Why it is a proof: every pose projects the four disks of a straight
// column onto a straight line of the undistorted image, so the total-least-squares misfit of the observed
// column to a line (undistorted pixels) is at most the pose's reprojection misfit there; the undistortion
// stretches distances by at most `gain` (largest Jacobian norm over the blobs, Frobenius >= spectral), so a
// labelling that passes the PnP gate (RMS <= gate/2 over 8 disks, distorted pixels) has a line misfit of at
// most gain^2 * 8 * (gate/2)^2. The test uses twice the gain: the Jacobian is taken at the blobs, not at the
// projections, which lie within sqrt(8) * gate/2 px of them, where it varies by far less than that.
// A mislabelled image (a displaced blob inside the eight) is off by tens of pixels and is caught; anything
// short of a sure rejection returns false and PnP decides as before. Only for straight columns (mm-level
// bow would need its own term): returns false otherwise.
// blobs: the image, undistorted once per sample; labels: its blob per disk.
bool surely_inconsistent(const CameraIntrinsics& cam, const TargetModel& target, const UndistortedBlobs& blobs,
                         const DiskLabels& labels, double gate_px) {
  constexpr double kStraightMm = 1e-6;
  if (column_bow_mm(target, 0) > kStraightMm || column_bow_mm(target, kRowsPerColumn) > kStraightMm) return false;
  const Eigen::Vector2d f(cam.K(0, 0), cam.K(1, 1));
  double gain = 0.0, misfit_sq = 0.0;
  for (std::size_t first = 0; first < kN; first += kRowsPerColumn) {
    std::array<Eigen::Vector2d, kRowsPerColumn> p;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t r = 0; r < kRowsPerColumn; ++r) {
      const NormalizedPoint& n = blobs.n[static_cast<std::size_t>(labels[first + r])];
      if (!n.converged) return false;
      p[r] = f.cwiseProduct(n.xy);  // undistorted pixels
      mean += p[r];
      gain = std::max(gain, (f.asDiagonal() * n.d_xy_d_uv).norm());
    }
    mean /= kRowsPerColumn;
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : p) scatter += (q - mean) * (q - mean).transpose();
    // Smallest eigenvalue of the scatter: the least sum of squared distances to any line.
    const double half_trace = 0.5 * scatter.trace();
    const double half_gap = std::hypot(0.5 * (scatter(0, 0) - scatter(1, 1)), scatter(0, 1));
    misfit_sq += std::max(0.0, half_trace - half_gap);
  }
  const double pass_limit_sq = (2.0 * gain) * (2.0 * gain) * kN * (0.5 * gate_px) * (0.5 * gate_px);
  return misfit_sq > pass_limit_sq;
}

// cv::solvePnP(SOLVEPNP_IPPE) on the labelled blobs, object -> camera; nothing when it fails.
std::optional<Eigen::Isometry3d> opencv_ippe(const CameraIntrinsics& cam, const std::array<cv::Point3d, kN>& object,
                                             std::span<const Eigen::Vector2d> uv, const DiskLabels& labels) {
  std::array<cv::Point2d, kN> image;
  for (std::size_t i = 0; i < kN; ++i) {
    const auto& q = uv[static_cast<std::size_t>(labels[i])];
    image[i] = {q.x(), q.y()};
  }
  cv::Matx33d K;
  cv::Matx<double, 1, 5> D;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = cam.K(r, c);
  for (int i = 0; i < 5; ++i) D(0, i) = cam.D(i);
  cv::Vec3d rvec, tvec;
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return std::nullopt;
  cv::Matx33d Rcv;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) cam_T_obj.linear()(r, c) = Rcv(r, c);
    cam_T_obj.translation()(r) = tvec(r);
  }
  return cam_T_obj;
}

// Monocular pose of the target from one image's eight labelled blobs, and the prediction of every disk in
// the other image. Returns false when PnP fails or the image's own labels are not self-consistent. The pose is
// cv::solvePnP's IPPE pose, computed by planar_pose_ippe where that is sure to be it (same problem, same
// solution up to rounding), else by cv::solvePnP itself. object: target.p_f0_hub as OpenCV points.
bool predict_other_image(const StereoModel& model, const TargetModel& target, const std::array<cv::Point3d, kN>& object,
                         bool from_left, std::span<const Eigen::Vector2d> uv, const DiskLabels& labels, double gate_px,
                         std::array<Eigen::Vector2d, kN>& predicted) {
  const CameraIntrinsics& cam = from_left ? model.left : model.right;
  PlanarImage pixels;
  for (std::size_t i = 0; i < kN; ++i) pixels[i] = uv[static_cast<std::size_t>(labels[i])];
  std::optional<Eigen::Isometry3d> pose = planar_pose_ippe(cam, target.p_f0_hub, pixels);
  if (!pose) pose = opencv_ippe(cam, object, uv, labels);
  if (!pose) return false;
  const Eigen::Isometry3d& cam_T_obj = *pose;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    const Eigen::Vector3d p_cam = cam_T_obj * target.p_f0_hub[i];
    if (!(p_cam.z() > 0.0)) return false;
    sum_sq += (project_to_pixel(cam, p_cam).uv - uv[static_cast<std::size_t>(labels[i])]).squaredNorm();
  }
  // A wrong blob among the eight shows as a PnP misfit; half the gate keeps the prediction well inside it.
  if (std::sqrt(sum_sq / kN) > 0.5 * gate_px) return false;
  const Eigen::Isometry3d other_T_cam = from_left ? model.left_T_right.inverse() : model.left_T_right;
  const CameraIntrinsics& other = from_left ? model.right : model.left;
  for (std::size_t i = 0; i < kN; ++i) {
    const Eigen::Vector3d p_other = other_T_cam * (cam_T_obj * target.p_f0_hub[i]);
    if (!(p_other.z() > 0.0)) return false;
    predicted[i] = project_to_pixel(other, p_other).uv;
  }
  return true;
}

// Labels the blobs of an image by nearest predicted disk. A disk gets a blob only when exactly one blob lies
// within the gate and no other blob is within twice the gate (no ambiguity).
std::array<int, kN> label_by_prediction(std::span<const Eigen::Vector2d> uv,
                                        const std::array<Eigen::Vector2d, kN>& predicted, double gate_px) {
  std::array<int, kN> blob_of{-1, -1, -1, -1, -1, -1, -1, -1};
  for (std::size_t d = 0; d < kN; ++d) {
    int best = -1, near = 0;
    double best_dist = 1e300;
    for (std::size_t b = 0; b < uv.size(); ++b) {
      const double dist = (uv[b] - predicted[d]).norm();
      if (dist < 2.0 * gate_px) ++near;
      if (dist < best_dist) best_dist = dist, best = static_cast<int>(b);
    }
    if (best_dist <= gate_px && near == 1) blob_of[d] = best;
  }
  return blob_of;
}

struct Decision {
  bool accepted = false;
  int winner = -1;
  std::string reason;
};

// The acceptance criterion (outlier_recovery.hpp) over the fitted hypotheses; the others count as absent.
Decision decide_fitted(const std::vector<Hypothesis>& hyps, const RecoveryParameters& p) {
  Decision d;
  int w = -1;
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    const auto& h = hyps[i];
    if (!competes(h, p)) continue;
    if (w < 0 || h.fit.rms_residual_mm < hyps[static_cast<std::size_t>(w)].fit.rms_residual_mm) w = static_cast<int>(i);
  }
  if (w < 0) {
    d.reason = "no disk set of at least " + std::to_string(p.min_disks) + " disks could be formed";
    return d;
  }
  const Hypothesis& W = hyps[static_cast<std::size_t>(w)];
  const double rw = W.fit.rms_residual_mm;
  if (rw > p.max_residual_mm) {
    d.reason = format("no consistent disk set: best rigid-fit residual %.3f mm > bound %.3f mm", rw, p.max_residual_mm);
    return d;
  }
  if (!plausible(W.fit.angles, p.max_abs_angle_deg)) {
    d.reason = format("best disk set gives an implausible pose (lag %.1f, flap %.1f, pitch %.1f deg)",
                      W.fit.angles.lag_deg, W.fit.angles.flap_deg, W.fit.angles.pitch_deg);
    return d;
  }
  int chosen = w;
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    const auto& h = hyps[i];
    if (!competes(h, p)) continue;
    if (angles_agree(h.fit.angles, W.fit.angles, p.pose_agreement_deg)) {
      const auto& c = hyps[static_cast<std::size_t>(chosen)];
      if (h.fit.rms_residual_mm <= p.max_residual_mm && h.count > c.count) chosen = static_cast<int>(i);
      continue;
    }
    const double r = h.fit.rms_residual_mm;
    if (r <= p.max_residual_mm || r < p.ambiguity_ratio * rw) {
      d.reason = format("ambiguous: two disk sets fit (residuals %.3f and %.3f mm) with poses %.2f deg apart", rw, r,
                        std::max({std::abs(h.fit.angles.lag_deg - W.fit.angles.lag_deg),
                                  std::abs(h.fit.angles.flap_deg - W.fit.angles.flap_deg),
                                  std::abs(h.fit.angles.pitch_deg - W.fit.angles.pitch_deg)}));
      return d;
    }
  }
  d.accepted = true;
  d.winner = chosen;
  return d;
}

// The acceptance criterion over all hypotheses, fitting only those that can matter. Let r_min be the least
// residual of the fitted ones. Fitted first: every hypothesis whose bound is within max_residual_mm. If then
// r_min <= max_residual_mm, r_min is W's residual (every other hypothesis has a residual above the bound),
// and a hypothesis whose bound is also >= ambiguity_ratio * r_min can neither be W, nor make W ambiguous
// (residual above the bound and >= ratio * W's), nor be chosen (that needs a residual within the bound):
// decide_fitted without it decides the same. Otherwise no hypothesis is within the bound: not accepted, and
// when the reason is wanted (it quotes the best residual) everything is fitted and decided as it is.
// reason_wanted false: the caller only uses an accepted decision (stage A).
template <typename FitOf>
Decision decide(std::vector<Hypothesis>& hyps, const RecoveryParameters& p, bool reason_wanted, FitOf&& fit_of) {
  auto usable = [&](const Hypothesis& h) { return h.count >= p.min_disks; };
  for (auto& h : hyps) {
    if (usable(h) && h.residual_bound_mm <= p.max_residual_mm) fit_of(h);
  }
  double r_min = 0.0;
  bool any = false;
  for (const auto& h : hyps) {
    if (!competes(h, p)) continue;
    if (!any || h.fit.rms_residual_mm < r_min) r_min = h.fit.rms_residual_mm;
    any = true;
  }
  if (!any || r_min > p.max_residual_mm) {
    if (!reason_wanted) return {};
    for (auto& h : hyps) {
      if (usable(h)) fit_of(h);
    }
    return decide_fitted(hyps, p);
  }
  for (auto& h : hyps) {
    if (usable(h) && h.residual_bound_mm < p.ambiguity_ratio * r_min) fit_of(h);
  }
  return decide_fitted(hyps, p);
}

}  // namespace

SolvedAssignment solve_assignment(const StereoModel& model, const TargetModel& target, const UndistortedBlobs& left,
                                  const UndistortedBlobs& right, const DiskAssignment& assignment,
                                  TriangulationMethod method) {
  return solve_with(target, assignment, [&](int l, int r) {
    const auto li = static_cast<std::size_t>(l), ri = static_cast<std::size_t>(r);
    return triangulate_undistorted(model, left.uv[li], left.n[li], right.uv[ri], right.n[ri], method);
  });
}

namespace {

// Why the blob counts rule recovery out; empty when they do not.
std::string count_refusal(std::size_t nl, std::size_t nr, const RecoveryParameters& params) {
  if (nl > static_cast<std::size_t>(params.max_blobs) || nr > static_cast<std::size_t>(params.max_blobs)) {
    return "too many blobs (left " + std::to_string(nl) + ", right " + std::to_string(nr) + ", at most " +
           std::to_string(params.max_blobs) + ")";
  }
  if (nl < static_cast<std::size_t>(params.min_disks) || nr < static_cast<std::size_t>(params.min_disks)) {
    return "too few blobs (left " + std::to_string(nl) + ", right " + std::to_string(nr) + ", at least " +
           std::to_string(params.min_disks) + ")";
  }
  return {};
}

}  // namespace

RecoveryResult recover_sample(const StereoModel& model, const TargetModel& target, const MatchingLayout& layout,
                              std::span<const Eigen::Vector2d> uv_left, std::span<const Eigen::Vector2d> uv_right,
                              const RecoveryParameters& params) {
  RecoveryResult result;
  result.reason = count_refusal(uv_left.size(), uv_right.size(), params);
  if (!result.reason.empty()) return result;
  return recover_sample(model, target, layout, undistort_blobs(model.left, uv_left),
                        undistort_blobs(model.right, uv_right), params);
}

RecoveryResult recover_sample(const StereoModel& model, const TargetModel& target, const MatchingLayout& layout,
                              const UndistortedBlobs& left, const UndistortedBlobs& right,
                              const RecoveryParameters& params) {
  RecoveryResult result;
  result.reason = count_refusal(left.uv.size(), right.uv.size(), params);
  if (!result.reason.empty()) return result;
  const std::span<const Eigen::Vector2d> uv_left = left.uv, uv_right = right.uv;
  const auto labels_left = match_disks(uv_left, layout.left, params.matching);
  const auto labels_right = match_disks(uv_right, layout.right, params.matching);
  std::vector<Hypothesis> hyps;
  hyps.reserve(64);
  PairTriangulations pairs(model, left, right, params.triangulation);
  auto point_of = [&](int l, int r) -> const TriangulatedPoint& { return pairs.get(l, r); };
  const DiskDistances model_distances = disk_distances(target);
  auto add = [&](const DiskAssignment& a) {
    if (count_used(a) >= params.min_disks) hyps.push_back(make_hypothesis(target, model_distances, a, point_of));
  };
  auto fit_of = [&](Hypothesis& h) { fit_hypothesis(target, h, point_of); };
  auto finish = [&](const Decision& d) {
    if (!d.accepted) {
      result.reason = d.reason;
      return;
    }
    result.recovered = true;
    // The winner with its points (for the sigma), from the same cached pairs; its fit was made from the same
    // points in the same order (fit_hypothesis), so it is solve_with's.
    const Hypothesis& winner = hyps[static_cast<std::size_t>(d.winner)];
    result.solution = gather_points(target, winner.assignment, point_of);
    result.solution.fit = winner.fit;
    const auto& a = result.solution.assignment;
    for (std::size_t i = 0; i < kN; ++i) {
      if (!uses(a, i)) result.dropped = kDiskLetters[i];
    }
    const int n_used = result.solution.count;
    result.reason = result.dropped != '\0'
                        ? std::string("disk ") + result.dropped + " dropped, solved from " + std::to_string(n_used)
                        : "spurious blob rejected, solved from " + std::to_string(n_used);
  };

  // Stage A: the eight-blob labellings minus one letter each.
  if (labels_left && labels_right) {
    for (std::size_t drop = 0; drop < kN; ++drop) {
      DiskAssignment a;
      for (std::size_t i = 0; i < kN; ++i) {
        if (i == drop) continue;
        a.left[i] = (*labels_left)[i];
        a.right[i] = (*labels_right)[i];
      }
      add(a);
    }
    const Decision d = decide(hyps, params, false, fit_of);
    if (d.accepted) {
      finish(d);
      return result;
    }
  }

  // Stage B: monocular prediction from a clean image, and removal of the extra blobs.
  std::array<cv::Point3d, kN> object;  // the target for cv::solvePnP
  for (std::size_t i = 0; i < kN; ++i) {
    const auto& p = target.p_f0_hub[i];
    object[i] = {p.x(), p.y(), p.z()};
  }
  // own: the image's blob of each disk (its own blob numbers).
  auto predict_and_add = [&](bool from_left, const DiskLabels& own) {
    const UndistortedBlobs& blobs_this = from_left ? left : right;
    const auto uv_other = from_left ? uv_right : uv_left;
    if (surely_inconsistent(from_left ? model.left : model.right, target, blobs_this, own, params.prediction_gate_px))
      return false;  // predict_other_image would reject it; skipping it changes nothing
    std::array<Eigen::Vector2d, kN> predicted;
    if (!predict_other_image(model, target, object, from_left, blobs_this.uv, own, params.prediction_gate_px,
                             predicted))
      return false;
    const auto other = label_by_prediction(uv_other, predicted, params.prediction_gate_px);
    DiskAssignment a;
    for (std::size_t i = 0; i < kN; ++i) {
      (from_left ? a.left : a.right)[i] = other[i] >= 0 ? own[i] : -1;
      (from_left ? a.right : a.left)[i] = other[i];
    }
    add(a);
    return true;
  };
  // Every way of keeping eight of the blobs of an image with extra blobs whose eight match, as labellings in
  // the image's own blob numbers, in next_permutation order of the kept-mask. Made once per image: both
  // sides of stage B can walk the same image's subsets.
  std::array<std::vector<DiskLabels>, 2> eights;
  std::array<bool, 2> eights_made{false, false};
  auto matching_eights = [&](bool left_image) -> const std::vector<DiskLabels>& {
    auto& out = eights[left_image ? 0 : 1];
    if (eights_made[left_image ? 0 : 1]) return out;
    eights_made[left_image ? 0 : 1] = true;
    const auto uv = left_image ? uv_left : uv_right;
    const std::size_t n = uv.size();
    std::array<Eigen::Vector2d, kN> kept;
    std::array<int, kN> index;
    std::array<bool, kMaxSelectedBlobs> keep{};
    std::fill(keep.begin() + static_cast<std::ptrdiff_t>(n - kN), keep.begin() + static_cast<std::ptrdiff_t>(n), true);
    do {  // next_permutation over the kept-mask, from the sorted one (kept blobs last)
      std::size_t k = 0;
      for (std::size_t b = 0; b < n; ++b) {
        if (keep[b]) kept[k] = uv[b], index[k++] = static_cast<int>(b);
      }
      const auto sub = match_disks(kept, left_image ? layout.left : layout.right, params.matching);
      if (!sub) continue;
      DiskLabels own;
      for (std::size_t i = 0; i < kN; ++i) own[i] = index[static_cast<std::size_t>((*sub)[i])];
      out.push_back(own);
    } while (std::next_permutation(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(n)));
    return out;
  };
  for (int side = 0; side < 2; ++side) {
    const bool from_left = side == 0;
    const auto& labels = from_left ? labels_left : labels_right;
    const auto uv_this = from_left ? uv_left : uv_right;
    const auto uv_other = from_left ? uv_right : uv_left;
    if (!labels) {
      // No clean image on this side: when it holds extra blobs (sunlight can add one to both images), each
      // eight-blob subset that matches and fits a monocular pose predicts the other image.
      if (uv_this.size() > kN) {
        for (const DiskLabels& own : matching_eights(from_left)) predict_and_add(from_left, own);
      }
      continue;
    }
    if (!predict_and_add(from_left, *labels)) continue;

    // The other image holds extra blobs: every way of keeping eight of them, matched as usual.
    if (uv_other.size() <= kN) continue;
    for (const DiskLabels& other_own : matching_eights(!from_left)) {
      DiskAssignment s;
      for (std::size_t i = 0; i < kN; ++i) {
        (from_left ? s.left : s.right)[i] = (*labels)[i];
        (from_left ? s.right : s.left)[i] = other_own[i];
      }
      add(s);
    }
  }
  finish(decide(hyps, params, true, fit_of));
  return result;
}

}  // namespace rsms::estimation
