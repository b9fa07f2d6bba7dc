#include "components/estimation/disk_matcher.hpp"

#include <algorithm>
#include <stdexcept>

#include "components/estimation/lens_model.hpp"

namespace rsms::estimation {
namespace {

using Group = std::array<int, kRowsPerColumn>;

// The image-left and image-right columns, each as blob indices (any order).
struct Split {
  Group image_left;
  Group image_right;
};

// Puts index i in `left` when is_left(i), else in `right`; fails unless both get exactly four.
template <typename IsLeft>
std::optional<Split> split_by(IsLeft is_left) {
  Split s{};
  int nl = 0, nr = 0;
  for (int i = 0; i < kDiskCount; ++i) {
    if (is_left(i)) {
      if (nl == kRowsPerColumn) return std::nullopt;
      s.image_left[static_cast<std::size_t>(nl++)] = i;
    } else {
      if (nr == kRowsPerColumn) return std::nullopt;
      s.image_right[static_cast<std::size_t>(nr++)] = i;
    }
  }
  return s;
}

std::optional<Split> split_splitting_line(std::span<const Eigen::Vector2d> uv) {
  Eigen::Vector2d centroid_I = Eigen::Vector2d::Zero();
  for (const auto& p : uv) centroid_I += p;
  centroid_I /= kDiskCount;
  // D1: the leftmost blob. D2: the third blob to the right of I (paper step 2: not the rightmost, so that J
  // stays away from I; not the first to the right, which may belong to the left column at large angles).
  int d1 = 0;
  std::array<int, kDiskCount> right_of_I{};
  int n_right = 0;
  for (int i = 0; i < kDiskCount; ++i) {
    if (uv[static_cast<std::size_t>(i)].x() < uv[static_cast<std::size_t>(d1)].x()) d1 = i;
    if (uv[static_cast<std::size_t>(i)].x() > centroid_I.x()) right_of_I[static_cast<std::size_t>(n_right++)] = i;
  }
  if (n_right == 0) return std::nullopt;
  // Insertion sort by x (at most eight entries; std::sort on a partial range trips GCC 12's -Warray-bounds).
  for (int i = 1; i < n_right; ++i) {
    for (int j = i; j > 0; --j) {
      auto& a = right_of_I[static_cast<std::size_t>(j - 1)];
      auto& b = right_of_I[static_cast<std::size_t>(j)];
      if (uv[static_cast<std::size_t>(b)].x() >= uv[static_cast<std::size_t>(a)].x()) break;
      std::swap(a, b);
    }
  }
  const int d2 = right_of_I[static_cast<std::size_t>(std::min(2, n_right - 1))];
  const Eigen::Vector2d point_J = 0.5 * (uv[static_cast<std::size_t>(d1)] + uv[static_cast<std::size_t>(d2)]);
  Eigen::Vector2d dir = point_J - centroid_I;
  if (dir.norm() < 1e-9) return std::nullopt;
  if (dir.y() < 0.0) dir = -dir;  // point the line down the image, so "left of it" means image-left
  return split_by([&](int i) {
    const Eigen::Vector2d r = uv[static_cast<std::size_t>(i)] - centroid_I;
    return dir.x() * r.y() - dir.y() * r.x() > 0.0;
  });
}

std::optional<Split> split_horizontal_spacing(std::span<const Eigen::Vector2d> uv) {
  std::array<int, kDiskCount> order{0, 1, 2, 3, 4, 5, 6, 7};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return uv[static_cast<std::size_t>(a)].x() < uv[static_cast<std::size_t>(b)].x(); });
  Split s{};
  std::copy(order.begin(), order.begin() + kRowsPerColumn, s.image_left.begin());
  std::copy(order.begin() + kRowsPerColumn, order.end(), s.image_right.begin());
  return s;
}

std::optional<Split> split_line_fit(std::span<const Eigen::Vector2d> uv) {
  // Least squares x = a*v + b (the columns run roughly along v, so x is regressed on v).
  double sv = 0, sx = 0, svv = 0, svx = 0;
  for (const auto& p : uv) {
    sv += p.y();
    sx += p.x();
    svv += p.y() * p.y();
    svx += p.y() * p.x();
  }
  const double n = kDiskCount;
  const double den = n * svv - sv * sv;
  if (den <= 1e-12) return std::nullopt;
  const double a = (n * svx - sv * sx) / den;
  const double b = (sx - a * sv) / n;
  return split_by([&](int i) {
    const auto& p = uv[static_cast<std::size_t>(i)];
    return p.x() < a * p.y() + b;
  });
}

// Orders a column by the vertical coordinate, first row first.
Group order_column(Group g, std::span<const Eigen::Vector2d> uv, bool first_row_on_top) {
  std::sort(g.begin(), g.end(), [&](int a, int b) {
    const double va = uv[static_cast<std::size_t>(a)].y(), vb = uv[static_cast<std::size_t>(b)].y();
    return first_row_on_top ? va < vb : va > vb;
  });
  return g;
}

}  // namespace

std::string to_string(MatchingMethod method) { return matching_method_name(method); }

const char* matching_method_name(MatchingMethod method) {
  switch (method) {
    case MatchingMethod::kSplittingLine:
      return "splitting-line";
    case MatchingMethod::kHorizontalSpacing:
      return "horizontal-spacing";
    case MatchingMethod::kLineFit:
      return "line-fit";
  }
  return "unknown";
}

std::optional<DiskLabels> match_disks(std::span<const Eigen::Vector2d> uv, const ImageLayout& layout,
                                      MatchingMethod method) {
  if (uv.size() != static_cast<std::size_t>(kDiskCount)) return std::nullopt;
  std::optional<Split> split;
  switch (method) {
    case MatchingMethod::kSplittingLine:
      split = split_splitting_line(uv);
      break;
    case MatchingMethod::kHorizontalSpacing:
      split = split_horizontal_spacing(uv);
      break;
    case MatchingMethod::kLineFit:
      split = split_line_fit(uv);
      break;
  }
  if (!split) return std::nullopt;
  const Group e_column =
      order_column(layout.e_column_on_left ? split->image_left : split->image_right, uv, layout.first_row_on_top);
  const Group f_column =
      order_column(layout.e_column_on_left ? split->image_right : split->image_left, uv, layout.first_row_on_top);
  DiskLabels labels{};
  std::copy(e_column.begin(), e_column.end(), labels.begin());
  std::copy(f_column.begin(), f_column.end(), labels.begin() + kRowsPerColumn);
  return labels;
}

MatchingLayout make_matching_layout(const StereoModel& model, const TargetModel& target) {
  const Eigen::Isometry3d left_T_hub = model.hub_T_left.inverse();
  const Eigen::Isometry3d right_T_hub = model.left_T_right.inverse() * left_T_hub;
  auto layout_of = [&](const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_hub, const char* name) {
    std::array<Eigen::Vector2d, kDiskCount> uv;
    for (std::size_t i = 0; i < kDiskCount; ++i) {
      const Eigen::Vector3d p_cam = cam_T_hub * target.p_f0_hub[i];
      if (!(p_cam.z() > 0.0)) {
        throw std::invalid_argument(std::string("matching layout: disk ") + kDiskLetters[i] + " is behind the " + name +
                                    " camera at zero angles");
      }
      uv[i] = project_to_pixel(camera, p_cam).uv;
    }
    auto mean_x = [&](int first) {
      double s = 0;
      for (int r = 0; r < kRowsPerColumn; ++r) s += uv[static_cast<std::size_t>(first + r)].x();
      return s / kRowsPerColumn;
    };
    ImageLayout layout;
    layout.e_column_on_left = mean_x(0) < mean_x(kRowsPerColumn);
    layout.first_row_on_top = uv[0].y() < uv[kRowsPerColumn - 1].y();
    // The layout is usable only if the matcher, given it, labels the zero pose correctly.
    const auto labels = match_disks(uv, layout, MatchingMethod::kSplittingLine);
    for (int i = 0; i < kDiskCount; ++i) {
      if (!labels || (*labels)[static_cast<std::size_t>(i)] != i) {
        throw std::invalid_argument(std::string("matching layout: the two target columns do not appear side by "
                                                "side in the ") +
                                    name + " image at zero angles (the splitting line cannot separate them)");
      }
    }
    return layout;
  };
  return {layout_of(model.left, left_T_hub, "left"), layout_of(model.right, right_T_hub, "right")};
}

}  // namespace rsms::estimation
