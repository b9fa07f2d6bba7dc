// Smart camera firmware model (components/smart_camera, LLR-CAM-007: <= 50 us per 640 x 480 image on one core,
// faster than each OpenCV path) against OpenCV on the same realistic target image: eight black disks of radius
// ~12 px on a white background with an illumination gradient and Gaussian noise.
//
// Run: rsms_blob_extraction_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Before timing, main() checks that the OpenCV paths find the same eight centroids as ours (exit 1 if not).
// OpenCV runs single-threaded (cv::setNumThreads(1)): the camera has one core for this.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/smart_camera/blob_extractor.hpp"

namespace {

using namespace rsms::smart_camera;

constexpr int kThreshold = 110;
constexpr int kMinArea = 20;
constexpr int kMaxArea = 5000;
constexpr int kShift = 4;

struct Point {
  double x, y;
};

// A 640x480 bench image: background 200..230 (gradient), n anti-aliased disks of intensity ~30 at the
// sub-pixel centre and radius disk(i) gives (x, y, r in px), Gaussian noise sigma 3.
cv::Mat bench_image(int n, const std::function<std::array<double, 3>(int)>& disk) {
  cv::Mat m(480, 640, CV_8UC1);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      m.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(200.0 + 20.0 * x / m.cols + 10.0 * y / m.rows);
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto [x, y, r] = disk(i);
    cv::circle(m, cv::Point(static_cast<int>(std::lround(x * 16)), static_cast<int>(std::lround(y * 16))),
               static_cast<int>(std::lround(r * 16)), cv::Scalar(30), cv::FILLED, cv::LINE_AA, kShift);
  }
  cv::Mat noise(m.size(), CV_16SC1), wide;
  cv::RNG(1).fill(noise, cv::RNG::NORMAL, 0.0, 3.0);
  m.convertTo(wide, CV_16SC1);
  wide += noise;
  wide.convertTo(m, CV_8UC1);
  return m;
}

// The bench image: 8 disks of radius 11.5..12.9 px on a 4 x 2 grid.
const cv::Mat& target_image() {
  static const cv::Mat img = bench_image(8, [](int i) {
    return std::array<double, 3>{170.0 + 95.0 * (i % 4) + 0.31 * i, 190.0 + 100.0 * (i / 4) + 0.57 * i, 11.5 + 0.2 * i};
  });
  return img;
}

// Scaling (issue 9 item 2): the same kind of image with n = 8..32 disks on an 8 x 4 grid, filled row by row.
const cv::Mat& grid_image(int n) {
  static std::array<cv::Mat, 33> images;
  cv::Mat& m = images[static_cast<std::size_t>(n)];
  if (m.empty()) {
    m = bench_image(n, [](int i) {
      return std::array<double, 3>{45.0 + 78.0 * (i % 8) + 0.31 * i, 70.0 + 110.0 * (i / 8) + 0.57 * i,
                                   11.5 + 0.05 * i};
    });
  }
  return m;
}

BlobExtractorConfig config() {
  BlobExtractorConfig c;
  c.threshold = kThreshold;
  c.min_area_px = kMinArea;
  c.max_area_px = kMaxArea;
  return c;
}

// --- the paths -------------------------------------------------------------------------------------------------

std::vector<Point> ours(BlobExtractor& extractor, const cv::Mat& img) {
  std::vector<Point> out;
  for (const Blob& b : extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step)).blobs) {
    out.push_back({b.x_px, b.y_px});
  }
  return out;
}

// Dark (< threshold) -> 255, like the firmware's rule.
void binarise(const cv::Mat& img, cv::Mat& binary) {
  cv::threshold(img, binary, kThreshold - 1, 255, cv::THRESH_BINARY_INV);
}

int connected_components(const cv::Mat& img, cv::Mat& binary, cv::Mat& labels, cv::Mat& stats, cv::Mat& centroids) {
  binarise(img, binary);
  return cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
}

std::vector<Point> connected_components_centroids(const cv::Mat& img) {
  cv::Mat binary, labels, stats, centroids;
  const int n = connected_components(img, binary, labels, stats, centroids);
  std::vector<Point> out;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area >= kMinArea && area <= kMaxArea) out.push_back({centroids.at<double>(i, 0), centroids.at<double>(i, 1)});
  }
  return out;
}

// Contour moments (Green's theorem over the boundary polygon through the edge pixels' centres): not the pixel
// mean, so its centroids differ from the others by a few hundredths of a pixel.
void contour_centroids(const cv::Mat& img, cv::Mat& binary, std::vector<std::vector<cv::Point>>& contours,
                       std::vector<Point>& out) {
  binarise(img, binary);
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  out.clear();
  for (const auto& contour : contours) {
    const cv::Moments m = cv::moments(contour);
    if (m.m00 >= kMinArea && m.m00 <= kMaxArea) out.push_back({m.m10 / m.m00, m.m01 / m.m00});
  }
}

cv::Ptr<cv::SimpleBlobDetector> blob_detector() {
  cv::SimpleBlobDetector::Params p;
  // One binarisation at the firmware's threshold (pixel > threshold - 1 -> 255; dark blobs are 0).
  p.minThreshold = kThreshold - 1;
  p.maxThreshold = kThreshold;
  p.thresholdStep = 1;
  p.minRepeatability = 1;
  p.minDistBetweenBlobs = 5;
  p.filterByColor = true;
  p.blobColor = 0;
  p.filterByArea = true;
  p.minArea = kMinArea;
  p.maxArea = kMaxArea;
  p.filterByCircularity = false;
  p.filterByInertia = false;
  p.filterByConvexity = false;
  return cv::SimpleBlobDetector::create(p);
}

std::vector<Point> detector_centroids(const cv::Mat& img) {
  std::vector<cv::KeyPoint> keypoints;
  blob_detector()->detect(img, keypoints);
  std::vector<Point> out;
  for (const auto& k : keypoints) out.push_back({k.pt.x, k.pt.y});
  return out;
}

// Largest distance from each of `want` to its nearest in `got` (and the counts must agree); -1 if they do not.
double max_difference(const std::vector<Point>& want, const std::vector<Point>& got) {
  if (want.size() != got.size()) return -1.0;
  double worst = 0.0;
  for (const Point& w : want) {
    double best = 1e300;
    for (const Point& g : got) best = std::min(best, std::hypot(w.x - g.x, w.y - g.y));
    worst = std::max(worst, best);
  }
  return worst;
}

// Not a timing check: every path must see the same eight disks before its time means anything.
bool same_centroids_everywhere() {
  const cv::Mat& img = target_image();
  BlobExtractor extractor(config());
  const std::vector<Point> mine = ours(extractor, img);
  std::vector<Point> contours_out;
  cv::Mat binary;
  std::vector<std::vector<cv::Point>> contours;
  contour_centroids(img, binary, contours, contours_out);
  const double cc = max_difference(mine, connected_components_centroids(img));
  const double fc = max_difference(mine, contours_out);
  const double sbd = max_difference(mine, detector_centroids(img));
  std::printf(
      "centroids found: ours %zu; max |ours - OpenCV| px: connectedComponentsWithStats %.3g, "
      "findContours+moments %.3g, SimpleBlobDetector %.3g\n",
      mine.size(), cc, fc, sbd);
  // Same pixels, same mean: equal to rounding. The contour paths use a boundary polygon: within 0.1 px.
  return mine.size() == 8 && cc >= 0.0 && cc <= 1e-9 && fc >= 0.0 && fc <= 0.1 && sbd >= 0.0 && sbd <= 0.1;
}

// --- the benchmarks --------------------------------------------------------------------------------------------

void BM_Ours_Extract(benchmark::State& state) {
  const cv::Mat& img = target_image();
  BlobExtractor extractor(config());
  for (auto _ : state) {
    const BlobExtraction e = extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step));
    benchmark::DoNotOptimize(e.blobs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Ours_Extract);

// What the camera does per trigger: image -> blobs -> frame -> wire bytes.
void BM_Ours_ImageToFrameBytes(benchmark::State& state) {
  const cv::Mat& img = target_image();
  BlobExtractor extractor(config());
  std::uint32_t counter = 0;
  std::byte bytes[rsms::acquisition::kMaxFrameBytes];
  for (auto _ : state) {
    const BlobExtraction e = extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step));
    const auto frame = to_camera_frame(e, 0, counter++, 3);
    benchmark::DoNotOptimize(rsms::acquisition::encode_frame(frame, bytes));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Ours_ImageToFrameBytes);

// The worst case of the saturation alarm: a third of the image in sunlight (every 64-pixel block there has
// saturated pixels to count).
void BM_Ours_Extract_SunlitImage(benchmark::State& state) {
  cv::Mat img = target_image().clone();
  img(cv::Rect(0, 0, img.cols, img.rows / 3)).setTo(cv::Scalar(255));
  BlobExtractor extractor(config());
  for (auto _ : state) {
    const BlobExtraction e = extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step));
    benchmark::DoNotOptimize(e.overexposed);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Ours_Extract_SunlitImage);

void BM_Ours_Extract_BlobCount(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const cv::Mat& img = grid_image(n);
  BlobExtractor extractor(config());
  std::size_t found = 0;
  for (auto _ : state) {
    const BlobExtraction e = extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step));
    found = e.blobs.size();
    benchmark::DoNotOptimize(e.blobs.data());
    benchmark::ClobberMemory();
  }
  if (found != static_cast<std::size_t>(n)) state.SkipWithError("the extractor did not find every disk");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Ours_Extract_BlobCount)->DenseRange(8, 32, 8);

void BM_OpenCv_ThresholdConnectedComponentsWithStats_BlobCount(benchmark::State& state) {
  const cv::Mat& img = grid_image(static_cast<int>(state.range(0)));
  cv::Mat binary, labels, stats, centroids;
  int components = 0;
  for (auto _ : state) {
    components = connected_components(img, binary, labels, stats, centroids);
    benchmark::ClobberMemory();
  }
  if (components - 1 != state.range(0)) state.SkipWithError("OpenCV did not find every disk");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpenCv_ThresholdConnectedComponentsWithStats_BlobCount)->DenseRange(8, 32, 8);

// Reference: one pass over the image that only binarises it.
void BM_OpenCv_Threshold(benchmark::State& state) {
  const cv::Mat& img = target_image();
  cv::Mat binary;
  for (auto _ : state) {
    binarise(img, binary);
    benchmark::DoNotOptimize(binary.data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpenCv_Threshold);

void BM_OpenCv_ThresholdConnectedComponentsWithStats(benchmark::State& state) {
  const cv::Mat& img = target_image();
  cv::Mat binary, labels, stats, centroids;
  for (auto _ : state) {
    benchmark::DoNotOptimize(connected_components(img, binary, labels, stats, centroids));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpenCv_ThresholdConnectedComponentsWithStats);

void BM_OpenCv_ThresholdFindContoursMoments(benchmark::State& state) {
  const cv::Mat& img = target_image();
  cv::Mat binary;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<Point> out;
  for (auto _ : state) {
    contour_centroids(img, binary, contours, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpenCv_ThresholdFindContoursMoments);

void BM_OpenCv_SimpleBlobDetector(benchmark::State& state) {
  const cv::Mat& img = target_image();
  const cv::Ptr<cv::SimpleBlobDetector> detector = blob_detector();
  std::vector<cv::KeyPoint> keypoints;
  for (auto _ : state) {
    detector->detect(img, keypoints);
    benchmark::DoNotOptimize(keypoints.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpenCv_SimpleBlobDetector);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!same_centroids_everywhere()) {
    std::fprintf(stderr, "rsms_blob_extraction_bench: the paths disagree on the centroids; not timing them\n");
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
