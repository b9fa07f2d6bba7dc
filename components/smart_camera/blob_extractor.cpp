#include "components/smart_camera/blob_extractor.hpp"

#include <emmintrin.h>  // SSE2: part of the x86-64 baseline, so no -march flag is needed

#include <algorithm>
#include <array>
#include <bit>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rsms::smart_camera {
namespace {

constexpr int kMaxImageSidePx = 1024;  // 10 integer bits of the link's 10.6 fixed point

// Runs a row can hold: dark and bright pixels alternate at best.
std::size_t max_runs(int width, int height) {
  return static_cast<std::size_t>(height) * static_cast<std::size_t>((width + 1) / 2);
}

std::string precondition(const char* what, long long value, const char* bound) {
  std::ostringstream why;
  why << "BlobExtractor::extract: " << what << " = " << value << " " << bound;
  return why.str();
}

}  // namespace

std::string validate(const BlobExtractorConfig& c) {
  std::ostringstream why;
  if (c.threshold < 1 || c.threshold > 255) {
    why << "threshold = " << c.threshold << " is outside 1..255";
  } else if (c.min_area_px < 1) {
    why << "min_area_px = " << c.min_area_px << " is below 1";
  } else if (c.max_area_px < c.min_area_px) {
    why << "max_area_px = " << c.max_area_px << " is below min_area_px = " << c.min_area_px;
  } else if (c.connectivity != 4 && c.connectivity != 8) {
    why << "connectivity = " << c.connectivity << " is neither 4 nor 8";
  } else if (c.saturation_level <= c.threshold || c.saturation_level > 255) {
    why << "saturation_level = " << c.saturation_level << " is outside " << c.threshold + 1
        << "..255 (above threshold = " << c.threshold << ")";
  } else if (!(c.saturation_fraction > 0.0 && c.saturation_fraction <= 1.0)) {
    why << "saturation_fraction = " << c.saturation_fraction << " is outside (0, 1]";
  } else if (c.max_width_px < 1 || c.max_width_px > kMaxImageSidePx) {
    why << "max_width_px = " << c.max_width_px << " is outside 1.." << kMaxImageSidePx
        << " (the camera link's 10.6 fixed-point range)";
  } else if (c.max_height_px < 1 || c.max_height_px > kMaxImageSidePx) {
    why << "max_height_px = " << c.max_height_px << " is outside 1.." << kMaxImageSidePx
        << " (the camera link's 10.6 fixed-point range)";
  }
  return why.str();
}

BlobExtractor::BlobExtractor(BlobExtractorConfig config) : config_(config) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("BlobExtractorConfig: " + why);
  }
  // Worst case for both the runs and the components: every other pixel dark. Sized once, here.
  const std::size_t runs = max_runs(config_.max_width_px, config_.max_height_px);
  run_start_.resize(runs);
  run_end_.resize(runs);
  parent_.resize(runs);
  component_of_run_.resize(runs);
  blobs_.resize(runs);
  run_row_begin_.resize(static_cast<std::size_t>(config_.max_height_px) + 1);
  reach_ = config_.connectivity == 8 ? 1 : 0;
}

std::uint32_t BlobExtractor::find_root(std::uint32_t run) {
  // Path halving: every visited run skips to its grandparent, which keeps the trees flat without recursion.
  while (parent_[run] != run) {
    parent_[run] = parent_[parent_[run]];
    run = parent_[run];
  }
  return run;
}

void BlobExtractor::close_run(std::int32_t start, std::int32_t end) {
  const std::uint32_t run = run_count_++;
  run_start_[run] = start;
  run_end_[run] = end;
  parent_[run] = run;
  // Previous-row run k touches [start, end) when run_end_[k] + reach > start and run_start_[k] < end + reach
  // (reach 1: a diagonal neighbour counts). Both rows are sorted, so the cursor only moves forward; it stays on
  // the last touching run, which may touch the next run of this row too.
  std::uint32_t k = prev_cursor_;
  while (k < prev_row_end_ && run_end_[k] + reach_ <= start) ++k;
  prev_cursor_ = k;
  for (; k < prev_row_end_ && run_start_[k] < end + reach_; ++k) {
    // The smaller index becomes the root, so a component's root is its first run in raster order; the
    // labelling pass relies on that.
    const std::uint32_t a = find_root(k);
    const std::uint32_t b = find_root(run);
    if (a < b) {
      parent_[b] = a;
    } else if (b < a) {
      parent_[a] = b;
    }
  }
}

// Finds the runs of pixels < threshold in one row and counts the pixels >= saturation_level; returns that count.
//
// Why this shape: the image is almost all bright background, so the cost that matters is how fast background is
// skipped. 64 pixels are tested at a time: the minimum of the four 16-byte vectors says whether any pixel is
// dark (the maximum, inside a run, whether all are), and the maximum whether any is saturated, so background
// costs two min/max trees, two compares and two movemasks per 64 pixels. Saturated pixels are counted per lane
// only in blocks that have one. Only a block with a run end in it is turned into a 64-bit mask whose set/clear
// transitions give the run ends with countr_zero, never a per-pixel loop. The row's last < 64 pixels use
// 16-pixel blocks, and the last < 16 a scalar loop, so no byte beyond the row's width is ever read.
std::uint32_t BlobExtractor::scan_row(const std::uint8_t* row, int width) {
  // v < threshold  <=>  saturating (threshold - v) != 0;  v >= level  <=>  saturating (level - v) == 0.
  // Unsigned saturating subtraction avoids the sign bias _mm_cmplt_epi8 would need.
  const __m128i thr = _mm_set1_epi8(static_cast<char>(config_.threshold));
  const __m128i sat = _mm_set1_epi8(static_cast<char>(config_.saturation_level));
  const __m128i zero = _mm_setzero_si128();
  __m128i sat_lanes = zero;  // saturated pixels per byte lane; flushed before a lane can wrap at 256
  __m128i sat_sum = zero;    // two 64-bit partial sums
  int sat_pending = 0;       // largest count any lane may hold
  const auto flush = [&] {
    sat_sum = _mm_add_epi64(sat_sum, _mm_sad_epu8(sat_lanes, zero));
    sat_lanes = zero;
    sat_pending = 0;
  };

  bool in_run = false;
  std::int32_t run_start = 0;
  // `dark` has bit i set when pixel x0 + i is dark; bits at and above `bits` are clear.
  const auto walk = [&](std::uint64_t dark, int x0, int bits) {
    const std::uint64_t valid = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    int from = 0;
    for (;;) {
      // Inside a run look for the next bright pixel, outside it for the next dark one.
      const std::uint64_t wanted = (in_run ? ~dark & valid : dark) & (~std::uint64_t{0} << from);
      if (wanted == 0) return;
      from = std::countr_zero(wanted);
      if (in_run) {
        close_run(run_start, x0 + from);
      } else {
        run_start = x0 + from;
      }
      in_run = !in_run;
    }
  };

  int x = 0;
  for (; x + 64 <= width; x += 64) {
    const auto* p = reinterpret_cast<const __m128i*>(row + x);
    const __m128i v0 = _mm_loadu_si128(p);
    const __m128i v1 = _mm_loadu_si128(p + 1);
    const __m128i v2 = _mm_loadu_si128(p + 2);
    const __m128i v3 = _mm_loadu_si128(p + 3);
    // The darkest and the brightest of the 64 pixels answer the common questions with one test each.
    const __m128i darkest = _mm_min_epu8(_mm_min_epu8(v0, v1), _mm_min_epu8(v2, v3));
    const __m128i brightest = _mm_max_epu8(_mm_max_epu8(v0, v1), _mm_max_epu8(v2, v3));
    if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(sat, brightest), zero)) != 0) {
      // Some pixel is saturated (rare but for sunlight): count them. Saturated lanes are 0xFF = -1.
      sat_lanes = _mm_sub_epi8(sat_lanes, _mm_cmpeq_epi8(_mm_subs_epu8(sat, v0), zero));
      sat_lanes = _mm_sub_epi8(sat_lanes, _mm_cmpeq_epi8(_mm_subs_epu8(sat, v1), zero));
      sat_lanes = _mm_sub_epi8(sat_lanes, _mm_cmpeq_epi8(_mm_subs_epu8(sat, v2), zero));
      sat_lanes = _mm_sub_epi8(sat_lanes, _mm_cmpeq_epi8(_mm_subs_epu8(sat, v3), zero));
      if ((sat_pending += 4) > 250) flush();
    }
    if (!in_run) {
      // Background: no pixel below the threshold.
      if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(thr, darkest), zero)) == 0xFFFF) continue;
    } else if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(thr, brightest), zero)) == 0) {
      continue;  // inside a long run: every pixel below the threshold
    }
    const auto bright_bits = [&](__m128i v) {
      return static_cast<std::uint64_t>(
          static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(thr, v), zero))));
    };
    const std::uint64_t bright =
        bright_bits(v0) | bright_bits(v1) << 16 | bright_bits(v2) << 32 | bright_bits(v3) << 48;
    walk(~bright, x, 64);
  }
  for (; x + 16 <= width; x += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
    sat_lanes = _mm_sub_epi8(sat_lanes, _mm_cmpeq_epi8(_mm_subs_epu8(sat, v), zero));
    ++sat_pending;
    const auto bright = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(thr, v), zero)));
    walk(~bright & 0xFFFFU, x, 16);
  }
  flush();
  std::uint32_t saturated = static_cast<std::uint32_t>(_mm_cvtsi128_si64(sat_sum)) +
                            static_cast<std::uint32_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sat_sum, sat_sum)));
  // Scalar tail (< 16 pixels): widths that are not a multiple of 16, and never a read past the row.
  if (x < width) {
    std::uint64_t dark = 0;
    for (int i = 0; x + i < width; ++i) {
      const int v = row[x + i];
      dark |= static_cast<std::uint64_t>(v < config_.threshold) << i;
      saturated += static_cast<std::uint32_t>(v >= config_.saturation_level);
    }
    walk(dark, x, width - x);
  }
  if (in_run) close_run(run_start, width);
  return saturated;
}

std::uint32_t BlobExtractor::label_components(int height) {
  // Runs in raster order; a component's root is its first run, so it is met before any other run of it and its
  // component number is known when the later runs need it.
  std::uint32_t components = 0;
  for (int y = 0; y < height; ++y) {
    for (std::uint32_t i = run_row_begin_[y]; i < run_row_begin_[y + 1]; ++i) {
      const std::uint32_t root = find_root(i);
      const std::int32_t start = run_start_[i];
      const std::int32_t last = run_end_[i] - 1;
      std::uint32_t c = 0;
      if (root == i) {
        c = components++;
        blobs_[c] = Blob{};
        blobs_[c].x_min = start;
        blobs_[c].x_max = last;
        blobs_[c].y_min = y;
      } else {
        c = component_of_run_[root];
      }
      component_of_run_[i] = c;
      Blob& b = blobs_[c];
      const std::int64_t length = last - start + 1;
      b.area_px += static_cast<std::uint32_t>(length);
      b.sum_x += (static_cast<std::int64_t>(start) + last) * length / 2;  // start + ... + last, exact
      b.sum_y += static_cast<std::int64_t>(y) * length;
      b.x_min = std::min(b.x_min, start);
      b.x_max = std::max(b.x_max, last);
      b.y_max = y;
    }
  }
  return components;
}

BlobExtraction BlobExtractor::extract(const std::uint8_t* pixels, int width, int height, std::ptrdiff_t stride) {
  if (width < 0 || width > config_.max_width_px) {
    throw std::invalid_argument(precondition("width", width, "is outside 0..max_width_px"));
  }
  if (height < 0 || height > config_.max_height_px) {
    throw std::invalid_argument(precondition("height", height, "is outside 0..max_height_px"));
  }
  BlobExtraction result;
  if (width == 0 || height == 0) return result;
  if (pixels == nullptr) throw std::invalid_argument("BlobExtractor::extract: pixels is null for a non-empty image");
  if (stride < width) throw std::invalid_argument(precondition("stride", stride, "is below the width"));

  run_count_ = 0;
  std::uint64_t saturated = 0;
  for (int y = 0; y < height; ++y) {
    prev_row_begin_ = y == 0 ? 0 : run_row_begin_[y - 1];
    prev_row_end_ = run_count_;
    prev_cursor_ = prev_row_begin_;
    run_row_begin_[y] = run_count_;
    saturated += scan_row(pixels + static_cast<std::ptrdiff_t>(y) * stride, width);
  }
  run_row_begin_[height] = run_count_;
  const std::uint32_t components = label_components(height);

  // Selection by area, compacting in place (the kept ones keep their raster order).
  std::size_t kept = 0;
  for (std::uint32_t c = 0; c < components; ++c) {
    Blob b = blobs_[c];
    if (b.area_px < static_cast<std::uint32_t>(config_.min_area_px) ||
        b.area_px > static_cast<std::uint32_t>(config_.max_area_px)) {
      continue;
    }
    b.x_px = static_cast<double>(b.sum_x) / b.area_px;
    b.y_px = static_cast<double>(b.sum_y) / b.area_px;
    blobs_[kept++] = b;
  }

  result.blobs = {blobs_.data(), kept};
  result.components = components;
  result.runs = run_count_;
  result.saturated_pixels = saturated;
  result.overexposed = static_cast<double>(saturated) >
                       config_.saturation_fraction * static_cast<double>(width) * static_cast<double>(height);
  return result;
}

acquisition::CameraFrame to_camera_frame(const BlobExtraction& extraction, std::uint8_t camera_id,
                                         std::uint32_t frame_counter, std::uint8_t trigger_index) noexcept {
  using acquisition::kMaxBlobs;
  acquisition::CameraFrame frame;
  frame.camera_id = camera_id;
  frame.frame_counter = frame_counter;
  frame.trigger_index = trigger_index;
  if (extraction.overexposed) frame.flags |= acquisition::kFlagOverexposed;

  const std::span<const Blob> blobs = extraction.blobs;
  std::array<std::uint32_t, kMaxBlobs> chosen{};  // indices into blobs
  std::size_t n = 0;
  if (blobs.size() <= kMaxBlobs) {
    for (; n < blobs.size(); ++n) chosen[n] = static_cast<std::uint32_t>(n);
  } else {
    frame.flags |= acquisition::kFlagBlobsOmitted;
    // The kMaxBlobs largest, kept sorted by decreasing area; an equal area does not displace an earlier blob.
    // Fixed storage, no allocation; the common test (smaller than the smallest kept) is one comparison.
    for (std::uint32_t i = 0; i < blobs.size(); ++i) {
      if (n == kMaxBlobs && blobs[i].area_px <= blobs[chosen[n - 1]].area_px) continue;
      std::size_t at = n < kMaxBlobs ? n++ : n - 1;
      while (at > 0 && blobs[chosen[at - 1]].area_px < blobs[i].area_px) {
        chosen[at] = chosen[at - 1];
        --at;
      }
      chosen[at] = i;
    }
    std::sort(chosen.begin(), chosen.begin() + static_cast<std::ptrdiff_t>(n));  // back to raster order
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Blob& b = blobs[chosen[i]];
    frame.blobs[i] = {static_cast<float>(b.x_px), static_cast<float>(b.y_px), static_cast<float>(b.area_px)};
  }
  frame.blob_count = static_cast<std::uint8_t>(n);
  return frame;
}

}  // namespace rsms::smart_camera
