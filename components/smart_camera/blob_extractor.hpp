#pragma once
// The smart camera's firmware model (paper §4.1, §4.3; docs/smart-camera.md): one 8-bit grayscale image ->
// fixed-threshold binarisation -> connected components -> selection by area -> centroids -> one camera link
// frame (components/acquisition/docs/camera-link-icd.md).
//
// It is the code a real embedded camera would run, so it depends on nothing but the C++ standard library and
// SSE2 (baseline x86-64), allocates nothing per image, and takes the image as pointer + stride.
//
// Pixel coordinates: origin at the centre of the top-left pixel, x right, y down; a blob's centroid is the mean
// of its pixels' (column, row) indices, exactly what cv::connectedComponentsWithStats reports.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "components/acquisition/frame_codec.hpp"

namespace rsms::smart_camera {

// Every key with its unit and limits; validate() checks them all.
struct BlobExtractorConfig {
  // A pixel belongs to a blob (a black disk of the target) when its intensity is < threshold. 1..255.
  int threshold = 110;
  // Components whose pixel count lies in [min_area_px, max_area_px] are blobs; the rest are dropped
  // (specks, glints, the sunlit sky). 1 <= min_area_px <= max_area_px.
  int min_area_px = 20;
  int max_area_px = 5000;
  // 8 (diagonal neighbours join, as OpenCV's default) or 4.
  int connectivity = 8;
  // Saturation alarm (frame flag kFlagOverexposed): more than saturation_fraction of the image's pixels at
  // or above saturation_level (sunlight in the lens washes the target out). saturation_level in
  // threshold+1..255 (a pixel cannot be both dark and saturated), saturation_fraction in (0, 1].
  int saturation_level = 250;
  double saturation_fraction = 0.25;
  // Largest image the preallocated buffers hold, px. 1..1024: the camera link's 10.6 fixed point covers
  // 0..1023.984 px, so a wider image could not be reported.
  int max_width_px = 640;
  int max_height_px = 480;
};

// Returns an empty string if `config` is usable, else the key, its value and the bound it breaks.
std::string validate(const BlobExtractorConfig& config);

// One connected component of below-threshold pixels.
struct Blob {
  double x_px = 0.0;       // centroid: sum_x / area (column index mean), px
  double y_px = 0.0;       // centroid: sum_y / area (row index mean), px
  std::int64_t sum_x = 0;  // exact sums of the pixels' column and row indices
  std::int64_t sum_y = 0;
  std::uint32_t area_px = 0;  // pixel count
  // Bounding box, inclusive pixel indices.
  std::int32_t x_min = 0;
  std::int32_t y_min = 0;
  std::int32_t x_max = 0;
  std::int32_t y_max = 0;
};

// What one image gave. The span points into the extractor's buffers: valid until its next extract().
struct BlobExtraction {
  std::span<const Blob> blobs;         // those that passed the area selection, in raster order of their first pixel
  std::size_t components = 0;          // connected components found before the area selection
  std::size_t runs = 0;                // horizontal runs of dark pixels (the work the labelling did)
  std::uint64_t saturated_pixels = 0;  // pixels >= saturation_level
  bool overexposed = false;            // saturated_pixels > saturation_fraction * width * height
};

// Extracts blobs from images of up to max_width_px x max_height_px. All buffers are sized in the constructor
// for the worst case (every other pixel dark), so extract() never allocates and never runs out of room.
//
// Algorithm: one pass over the rows finds the runs of dark pixels (16 and 64 bytes at a time with SSE2 over
// background) and joins each run to the previous row's runs it touches with union-find; a second pass over the
// runs (not the pixels) sums area, x, y and the bounding box per component. Cost: one read of the image plus
// work proportional to the number of runs.
class BlobExtractor {
 public:
  // Throws std::invalid_argument with validate()'s text if `config` is not usable.
  explicit BlobExtractor(BlobExtractorConfig config);

  // `pixels` points at the top-left pixel; row r starts at pixels + r * stride. Preconditions (else
  // std::invalid_argument naming the value and bound): 0 <= width <= max_width_px, 0 <= height <= max_height_px,
  // stride >= width, pixels != nullptr unless the image is empty. Only the width x height pixels are read.
  BlobExtraction extract(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride);

  const BlobExtractorConfig& config() const { return config_; }

 private:
  // Closes the run [start, end) of the current row and joins it to the touching runs of the previous row.
  void close_run(std::int32_t start, std::int32_t end);
  std::uint32_t find_root(std::uint32_t run);
  std::uint32_t scan_row(const std::uint8_t* row, int width);
  // Sums each component's runs into blobs_[0..n) in raster order of their first pixel; returns n.
  std::uint32_t label_components(int height);

  BlobExtractorConfig config_;
  // Runs of dark pixels of the current image, row by row; run_row_begin_[y] is the first run of row y.
  std::vector<std::int32_t> run_start_;
  std::vector<std::int32_t> run_end_;  // exclusive
  std::vector<std::uint32_t> parent_;  // union-find forest over runs; a root is its component's first run
  std::vector<std::uint32_t> component_of_run_;
  std::vector<std::uint32_t> run_row_begin_;
  std::vector<Blob> blobs_;
  // Per-image scan state.
  std::uint32_t run_count_ = 0;
  std::uint32_t prev_row_begin_ = 0;  // previous row's runs: [prev_row_begin_, prev_row_end_)
  std::uint32_t prev_row_end_ = 0;
  std::uint32_t prev_cursor_ = 0;  // first previous-row run that may still touch a run of this row
  std::int32_t reach_ = 1;         // 1 for 8-connectivity (a diagonal touch joins), 0 for 4-connectivity
};

// The camera link frame for one image (ICD §2-§4): at most kMaxBlobs blobs; with more, the kMaxBlobs largest
// (ties: the earlier in raster order) and kFlagBlobsOmitted. kFlagOverexposed when the saturation alarm is on.
// Blobs in raster order. x, y are sent as unsigned 10.6 fixed point by encode_frame (resolution 1/64 px,
// rounding error <= 1/128 px); the area saturates at 65535 on the wire.
acquisition::CameraFrame to_camera_frame(const BlobExtraction& extraction, std::uint8_t camera_id,
                                         std::uint32_t frame_counter, std::uint8_t trigger_index) noexcept;

}  // namespace rsms::smart_camera
