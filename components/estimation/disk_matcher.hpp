#pragma once
// Disk matching (paper §3.2): which blob of an image is which disk, so that left and right blobs can be
// paired by letter for triangulation. Three methods behind one function:
//   kSplittingLine      the paper's method: a line through the centroid I of the eight blobs and the point J
//                       midway between D1 (the leftmost blob) and D2 (the third blob to the right of I)
//                       splits the two columns; each column is ordered by the vertical coordinate.
//   kHorizontalSpacing  the earlier method of the paper's ref. [31]: the four leftmost blobs are one column,
//                       the four rightmost the other. Fails when a disk of the right column lies left of a
//                       disk of the left column (large pitch and flap; paper Figure 3 top, Table 3 #18).
//   kLineFit            a least-squares line x = a*v + b through the eight centroids splits the columns.
//                       Fails when perspective skews the target (paper Figure 3 bottom, Table 3 #6).
// Nothing about the installation is hard-coded: which column appears on the left of each image and which end
// of a column is E/F comes from a MatchingLayout made once from the calibration and the target file.
// Pixels: distorted image, origin at the centre of the top-left pixel, x right, y (v) down.
#include <Eigen/Core>

#include <array>
#include <optional>
#include <span>
#include <string>

#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::estimation {

enum class MatchingMethod { kSplittingLine, kHorizontalSpacing, kLineFit };

std::string to_string(MatchingMethod method);             // "splitting-line", "horizontal-spacing", "line-fit"
const char* matching_method_name(MatchingMethod method);  // the same, without an allocation

// How the target looks in one image at zero blade angles.
struct ImageLayout {
  bool e_column_on_left = true;  // the E, A, D, H column is the one on the left of the image
  bool first_row_on_top = true;  // E and F (the first row) have the smallest vertical coordinate
};

struct MatchingLayout {
  ImageLayout left;
  ImageLayout right;
};

// Projects p_f0 at zero angles into both images and reads the layout from it. Throws std::invalid_argument,
// naming the image, when the two columns do not appear side by side there (the splitting line does not
// separate them at zero angles), or when a disk is behind a camera.
MatchingLayout make_matching_layout(const StereoModel& model, const TargetModel& target);

// For each disk in kDiskLetters order, the index of its blob in `uv`.
using DiskLabels = std::array<int, kDiskCount>;

// Labels the eight blobs of one image. Returns nothing when `uv` does not hold exactly eight points or the
// method cannot split them into two columns of four.
std::optional<DiskLabels> match_disks(std::span<const Eigen::Vector2d> uv, const ImageLayout& layout,
                                      MatchingMethod method = MatchingMethod::kSplittingLine);

}  // namespace rsms::estimation
