// The smart camera firmware model against OpenCV on synthetic target images: components, areas, bounding boxes
// and centroids equal to cv::connectedComponentsWithStats (same threshold, same connectivity); area selection;
// the 32-blob cap and its flag; the saturation alarm; the camera link round trip; configuration errors; edge
// cases of the image geometry (empty, all dark, odd widths, stride > width, blobs on the border); and no heap
// allocation per image.
#include "components/smart_camera/blob_extractor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::smart_camera;
namespace acq = rsms::acquisition;

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kThreshold = 110;
constexpr int kShift = 4;  // cv::circle / cv::ellipse sub-pixel bits: positions in 1/16 px

// A config that keeps every component, for comparing all of them with OpenCV.
BlobExtractorConfig keep_all(int connectivity = 8, int max_side = 640) {
  BlobExtractorConfig c;
  c.threshold = kThreshold;
  c.min_area_px = 1;
  c.max_area_px = 1 << 30;
  c.connectivity = connectivity;
  c.max_width_px = max_side;
  c.max_height_px = max_side;
  return c;
}

// White background 200..230 with a diagonal illumination gradient (the strobe is not uniform).
cv::Mat background(int width = kWidth, int height = kHeight) {
  cv::Mat img(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(200.0 + 20.0 * x / width + 10.0 * y / height);
    }
  }
  return img;
}

// Gaussian sensor noise (seeded).
void add_noise(cv::Mat& img, double sigma, std::uint64_t seed) {
  cv::Mat noise(img.size(), CV_16SC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat wide;
  img.convertTo(wide, CV_16SC1);
  wide += noise;
  wide.convertTo(img, CV_8UC1);  // saturates
}

cv::Point sub_px(double x, double y) {
  return {static_cast<int>(std::lround(x * (1 << kShift))), static_cast<int>(std::lround(y * (1 << kShift)))};
}

// An anti-aliased black disk at a sub-pixel centre.
void disk(cv::Mat& img, double x, double y, double radius, int value = 30) {
  cv::circle(img, sub_px(x, y), static_cast<int>(std::lround(radius * (1 << kShift))), cv::Scalar(value), cv::FILLED,
             cv::LINE_AA, kShift);
}

void ellipse(cv::Mat& img, double x, double y, double a, double b, double angle_deg, int value = 30) {
  cv::ellipse(img, sub_px(x, y), cv::Size(static_cast<int>(a * (1 << kShift)), static_cast<int>(b * (1 << kShift))),
              angle_deg, 0.0, 360.0, cv::Scalar(value), cv::FILLED, cv::LINE_AA, kShift);
}

// The eight-disk target (paper §3: two rows E A D H / F B C G), radii 8..20 px, at sub-pixel positions.
cv::Mat target_image(std::uint64_t seed = 1) {
  cv::Mat img = background();
  const double radius[8] = {12.0, 8.3, 15.7, 20.0, 10.1, 13.4, 17.9, 9.2};
  for (int i = 0; i < 8; ++i) {
    disk(img, 150.0 + 100.0 * (i % 4) + 0.37 * i, 180.0 + 120.0 * (i / 4) + 0.61 * i, radius[i], 25 + 3 * i);
  }
  add_noise(img, 3.0, seed);
  return img;
}

struct RefBlob {
  int x_min, y_min, x_max, y_max;
  std::uint32_t area;
  double x, y;
  auto key() const { return std::tie(y_min, x_min, y_max, x_max, area, x, y); }
};

// cv::threshold + cv::connectedComponentsWithStats with the firmware's rule: dark means intensity < threshold.
std::vector<RefBlob> opencv_components(const cv::Mat& img, int threshold, int connectivity) {
  cv::Mat binary, labels, stats, centroids;
  cv::threshold(img, binary, threshold - 1, 255, cv::THRESH_BINARY_INV);  // v <= threshold - 1 -> 255
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, connectivity, CV_32S);
  std::vector<RefBlob> out;
  for (int i = 1; i < n; ++i) {  // label 0 is the background
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    out.push_back({x, y, x + stats.at<int>(i, cv::CC_STAT_WIDTH) - 1, y + stats.at<int>(i, cv::CC_STAT_HEIGHT) - 1,
                   static_cast<std::uint32_t>(stats.at<int>(i, cv::CC_STAT_AREA)), centroids.at<double>(i, 0),
                   centroids.at<double>(i, 1)});
  }
  std::sort(out.begin(), out.end(), [](const RefBlob& a, const RefBlob& b) { return a.key() < b.key(); });
  return out;
}

std::vector<RefBlob> ours(const BlobExtraction& e) {
  std::vector<RefBlob> out;
  for (const Blob& b : e.blobs) out.push_back({b.x_min, b.y_min, b.x_max, b.y_max, b.area_px, b.x_px, b.y_px});
  std::sort(out.begin(), out.end(), [](const RefBlob& a, const RefBlob& b) { return a.key() < b.key(); });
  return out;
}

double g_max_centroid_difference_px = 0.0;  // over the whole run, printed by the environment below

// Same components, same areas and bounding boxes, centroids within 1e-9 px (LLR-CAM-001 asks for 0.05 px; both
// compute the mean of the same integer indices, so they agree to rounding).
void expect_same_as_opencv(const BlobExtraction& e, const cv::Mat& img, int threshold, int connectivity) {
  const std::vector<RefBlob> ref = opencv_components(img, threshold, connectivity);
  const std::vector<RefBlob> got = ours(e);
  ASSERT_EQ(e.components, ref.size());
  ASSERT_EQ(got.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    SCOPED_TRACE("component " + std::to_string(i));
    EXPECT_EQ(got[i].area, ref[i].area);
    EXPECT_EQ(got[i].x_min, ref[i].x_min);
    EXPECT_EQ(got[i].y_min, ref[i].y_min);
    EXPECT_EQ(got[i].x_max, ref[i].x_max);
    EXPECT_EQ(got[i].y_max, ref[i].y_max);
    EXPECT_NEAR(got[i].x, ref[i].x, 1e-9);
    EXPECT_NEAR(got[i].y, ref[i].y, 1e-9);
    g_max_centroid_difference_px =
        std::max({g_max_centroid_difference_px, std::abs(got[i].x - ref[i].x), std::abs(got[i].y - ref[i].y)});
  }
}

class ReportMaxDifference : public ::testing::Environment {
 public:
  void TearDown() override {
    std::printf("max |centroid - OpenCV centroid| over all compared components: %.3g px\n",
                g_max_centroid_difference_px);
  }
};
[[maybe_unused]] const auto* const g_report = ::testing::AddGlobalTestEnvironment(new ReportMaxDifference);

BlobExtraction run(BlobExtractor& extractor, const cv::Mat& img) {
  return extractor.extract(img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step));
}

TEST(BlobExtractor, EightDiskTargetMatchesOpenCvConnectedComponents) {
  RSMS_VERIFIES("LLR-CAM-001");
  const cv::Mat img = target_image();
  BlobExtractor all(keep_all());
  expect_same_as_opencv(run(all, img), img, kThreshold, 8);

  // With the default area selection exactly the eight disks remain, each near where it was drawn.
  BlobExtractor extractor({});
  const BlobExtraction e = run(extractor, img);
  ASSERT_EQ(e.blobs.size(), 8U);
  for (int i = 0; i < 8; ++i) {
    const double x = 150.0 + 100.0 * (i % 4) + 0.37 * i, y = 180.0 + 120.0 * (i / 4) + 0.61 * i;
    const auto nearest = std::min_element(e.blobs.begin(), e.blobs.end(), [&](const Blob& a, const Blob& b) {
      return std::hypot(a.x_px - x, a.y_px - y) < std::hypot(b.x_px - x, b.y_px - y);
    });
    EXPECT_NEAR(nearest->x_px, x, 0.1) << i;
    EXPECT_NEAR(nearest->y_px, y, 0.1) << i;
  }
  EXPECT_FALSE(e.overexposed);
}

TEST(BlobExtractor, EllipsesCutByTheImageBorderMatchOpenCv) {
  RSMS_VERIFIES("LLR-CAM-001");
  cv::Mat img = background();
  ellipse(img, 0.3, 100.6, 14.0, 9.0, 30.0);              // left edge
  ellipse(img, kWidth - 1.2, 300.25, 18.0, 11.0, -20.0);  // right edge
  ellipse(img, 320.7, 0.1, 20.0, 8.0, 0.0);               // top edge
  ellipse(img, 200.4, kHeight - 0.6, 10.0, 16.0, 45.0);   // bottom edge
  disk(img, 2.0, 2.0, 12.0);                              // top-left corner
  disk(img, kWidth - 3.0, kHeight - 2.5, 15.0);           // bottom-right corner
  ellipse(img, 400.5, 240.3, 19.0, 8.0, 63.0, 60);        // an inclined one inside, for good measure
  add_noise(img, 3.0, 2);
  BlobExtractor extractor(keep_all());
  const BlobExtraction e = run(extractor, img);
  EXPECT_EQ(e.components, 7U);
  expect_same_as_opencv(e, img, kThreshold, 8);
}

TEST(BlobExtractor, UShapedAndStaircaseBlobsAreMergedByUnionFind) {
  RSMS_VERIFIES("LLR-CAM-001");
  cv::Mat img(100, 200, CV_8UC1, cv::Scalar(220));
  // U: two arms seen as separate runs for 30 rows, joined only by the bottom bar.
  cv::rectangle(img, cv::Rect(10, 10, 6, 40), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(40, 10, 6, 40), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(10, 44, 36, 6), cv::Scalar(20), cv::FILLED);
  // W: three arms joined at the bottom at two different places (two merges of roots made earlier).
  for (int arm = 0; arm < 3; ++arm) cv::rectangle(img, cv::Rect(60 + 20 * arm, 10, 4, 30), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(60, 36, 24, 4), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(80, 40, 24, 3), cv::Scalar(20), cv::FILLED);
  // A staircase of single pixels touching only diagonally: one blob with 8-connectivity, 15 with 4.
  for (int i = 0; i < 15; ++i) img.at<std::uint8_t>(20 + i, 150 + i) = 10;
  // A U opening downwards whose right arm starts first: the later root must merge into the earlier one.
  cv::rectangle(img, cv::Rect(120, 60, 30, 4), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(120, 64, 4, 20), cv::Scalar(20), cv::FILLED);
  cv::rectangle(img, cv::Rect(146, 55, 4, 29), cv::Scalar(20), cv::FILLED);

  BlobExtractor eight(keep_all(8));
  const BlobExtraction e8 = run(eight, img);
  EXPECT_EQ(e8.components, 4U);  // U, W, staircase, inverted U
  expect_same_as_opencv(e8, img, kThreshold, 8);
  BlobExtractor four(keep_all(4));
  const BlobExtraction e4 = run(four, img);
  EXPECT_EQ(e4.components, 3U + 15U);
  expect_same_as_opencv(e4, img, kThreshold, 4);
}

TEST(BlobExtractor, RandomImagesMatchOpenCvForBothConnectivities) {
  RSMS_VERIFIES("LLR-CAM-001");
  cv::RNG rng(7);
  for (const int width : {1, 2, 15, 16, 17, 63, 64, 65, 79, 128, 143, 640}) {
    for (const double dark_fraction : {0.05, 0.5, 0.95}) {
      SCOPED_TRACE("width " + std::to_string(width) + " dark fraction " + std::to_string(dark_fraction));
      // Uniform noise: every run length, every merge pattern, thousands of components.
      cv::Mat img(57, width, CV_8UC1);
      rng.fill(img, cv::RNG::UNIFORM, 0, 256);
      const int threshold = static_cast<int>(std::lround(256 * dark_fraction));
      BlobExtractorConfig c8 = keep_all(8);
      c8.max_width_px = width;  // buffers exactly as large as the image: no slack hides an overrun
      c8.max_height_px = img.rows;
      c8.threshold = threshold;
      c8.saturation_level = 255;
      BlobExtractorConfig c4 = c8;
      c4.connectivity = 4;
      BlobExtractor e8(c8), e4(c4);
      expect_same_as_opencv(run(e8, img), img, threshold, 8);
      expect_same_as_opencv(run(e4, img), img, threshold, 4);
    }
  }
}

TEST(BlobExtractor, OddWidthsAndStrideLargerThanWidthReadOnlyTheImage) {
  RSMS_VERIFIES("LLR-CAM-001", "LLR-CAM-006");
  // The image is a window of a larger buffer whose pixels outside the window are all dark: a read past the
  // window's width (or a row mixed up with the stride) would grow or merge blobs, and OpenCV on a copy of the
  // window would disagree.
  const cv::Mat full = target_image(3);
  for (const int width : {1, 7, 16, 31, 33, 47, 95, 97, 161, 333, 637}) {
    SCOPED_TRACE("width " + std::to_string(width));
    cv::Mat buffer(kHeight + 2, kWidth + 9, CV_8UC1, cv::Scalar(0));
    const cv::Rect window(3, 1, width, kHeight);
    full(cv::Rect(0, 0, width, kHeight)).copyTo(buffer(window));
    const cv::Mat view = buffer(window);
    ASSERT_GT(view.step, static_cast<std::size_t>(width));
    BlobExtractor extractor(keep_all());
    const BlobExtraction e = run(extractor, view);
    expect_same_as_opencv(e, view.clone(), kThreshold, 8);
    for (const Blob& b : e.blobs) EXPECT_LT(b.x_max, width);
    // The same pixels in a buffer of exactly width x height bytes (stride = width): a read past the last row's
    // end is outside the allocation, which the sanitizer build (scripts/run-tests.sh --sanitize) reports.
    const cv::Mat copy = view.clone();
    const std::vector<std::uint8_t> exact(copy.datastart, copy.dataend);
    ASSERT_EQ(exact.size(), static_cast<std::size_t>(width) * kHeight);
    const BlobExtraction packed = extractor.extract(exact.data(), width, kHeight, width);
    expect_same_as_opencv(packed, copy, kThreshold, 8);
  }
}

TEST(BlobExtractor, AreaSelectionKeepsExactlyTheBlobsWithinTheBounds) {
  RSMS_VERIFIES("LLR-CAM-002", "LLR-CAM-001");
  cv::Mat img(200, 300, CV_8UC1, cv::Scalar(220));
  // Rectangles of known pixel counts around the bounds min 20, max 300: 1, 19, 20, 21, 150, 299, 300, 301 px.
  const cv::Size sizes[] = {{1, 1}, {1, 19}, {1, 20}, {3, 7}, {10, 15}, {13, 23}, {10, 30}, {7, 43}};
  int x = 5;
  for (const cv::Size size : sizes) {
    cv::rectangle(img, cv::Rect({x, 100}, size), cv::Scalar(20), cv::FILLED);
    x += size.width + 3;
  }
  cv::rectangle(img, cv::Rect(200, 20, 50, 100), cv::Scalar(20), cv::FILLED);  // 5000 px
  BlobExtractorConfig c;
  c.min_area_px = 20;
  c.max_area_px = 300;
  BlobExtractor extractor(c);
  const BlobExtraction e = run(extractor, img);
  EXPECT_EQ(e.components, std::size(sizes) + 1);
  std::vector<std::uint32_t> kept;
  for (const Blob& b : e.blobs) kept.push_back(b.area_px);
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(kept, (std::vector<std::uint32_t>{20, 21, 150, 299, 300}));
}

TEST(BlobExtractor, MoreThan32BlobsSendsThe32LargestAndSetsTheFlag) {
  RSMS_VERIFIES("LLR-CAM-002", "LLR-CAM-004");
  cv::Mat img = target_image(4);
  // 40 specks (sunlight glints on dirt), radii 2.6..4.5 px, all smaller than any disk.
  for (int i = 0; i < 40; ++i) disk(img, 20.0 + 15.0 * i + 0.3, 40.0 + 9.0 * (i % 5) + 0.2 * i, 2.6 + 0.05 * i, 20);
  BlobExtractorConfig c;
  c.min_area_px = 10;
  BlobExtractor extractor(c);
  const BlobExtraction e = run(extractor, img);
  ASSERT_EQ(e.blobs.size(), 48U);
  BlobExtractor all(keep_all());
  expect_same_as_opencv(run(all, img), img, kThreshold, 8);

  const acq::CameraFrame f = to_camera_frame(e, 1, 77, 3);
  EXPECT_EQ(f.blob_count, acq::kMaxBlobs);
  EXPECT_EQ(f.flags, acq::kFlagBlobsOmitted);
  // Everything sent is at least as large as everything omitted, and every disk (area > 150) was sent.
  std::vector<std::uint32_t> areas;
  for (const Blob& b : e.blobs) areas.push_back(b.area_px);
  std::sort(areas.rbegin(), areas.rend());
  float smallest_sent = 1e9F;
  int disks_sent = 0;
  for (const acq::FrameBlob& b : f.used_blobs()) {
    smallest_sent = std::min(smallest_sent, b.area_px);
    disks_sent += b.area_px > 150.0F;
  }
  EXPECT_EQ(disks_sent, 8);
  EXPECT_EQ(smallest_sent, static_cast<float>(areas[acq::kMaxBlobs - 1]));
  EXPECT_GE(static_cast<std::uint32_t>(smallest_sent), areas[acq::kMaxBlobs]);
  // Sent in raster order (of each blob's first pixel: y_min, then x_min), each one a blob that was found.
  for (std::size_t i = 0; i < f.blob_count; ++i) {
    const auto found = std::find_if(e.blobs.begin(), e.blobs.end(), [&](const Blob& b) {
      return static_cast<float>(b.x_px) == f.blobs[i].x_px && static_cast<float>(b.y_px) == f.blobs[i].y_px;
    });
    ASSERT_NE(found, e.blobs.end());
  }

  // Exactly 32 blobs (8 disks, 24 specks): all sent, no flag.
  cv::Mat img32 = target_image(4);
  for (int i = 0; i < 24; ++i) disk(img32, 20.0 + 15.0 * i + 0.3, 40.0 + 9.0 * (i % 5) + 0.2 * i, 2.6 + 0.05 * i, 20);
  const BlobExtraction e32 = run(extractor, img32);
  ASSERT_EQ(e32.blobs.size(), 32U);
  const acq::CameraFrame f32 = to_camera_frame(e32, 0, 1, 0);
  EXPECT_EQ(f32.blob_count, 32U);
  EXPECT_EQ(f32.flags, 0U);
}

TEST(BlobExtractor, SaturationAlarmAboveTheConfiguredFractionOfSaturatedPixels) {
  RSMS_VERIFIES("LLR-CAM-003", "LLR-CAM-001");
  BlobExtractorConfig c;
  c.saturation_level = 250;
  c.saturation_fraction = 0.25;
  BlobExtractor extractor(c);
  for (const int patch_rows : {0, 100, 119, 120, 121, 150}) {
    SCOPED_TRACE("sunlight rows " + std::to_string(patch_rows));
    cv::Mat img = target_image(5);
    // Sunlight across the top of the image, 250..255 (at or above the level), and just below the level under it.
    if (patch_rows > 0) {
      cv::Mat sun = img(cv::Rect(0, 0, kWidth, patch_rows));
      cv::RNG(6).fill(sun, cv::RNG::UNIFORM, 250, 256);
    }
    img.row(patch_rows).setTo(cv::Scalar(249));
    const BlobExtraction e = run(extractor, img);
    const auto expected = static_cast<std::uint64_t>(cv::countNonZero(img >= 250));
    EXPECT_EQ(e.saturated_pixels, expected);
    EXPECT_EQ(e.overexposed, static_cast<double>(expected) > 0.25 * kWidth * kHeight);
    EXPECT_EQ(e.overexposed, patch_rows >= 121);
    EXPECT_EQ((to_camera_frame(e, 0, 0, 0).flags & acq::kFlagOverexposed) != 0, e.overexposed);
    EXPECT_EQ(e.blobs.size(), 8U);  // the disks are below the patch
  }
}

TEST(BlobExtractor, FrameRoundTripThroughTheCameraLinkWithinHalfAStep) {
  RSMS_VERIFIES("LLR-CAM-004", "LLR-CAM-001");
  BlobExtractor extractor({});
  const cv::Mat img = target_image(8);
  const BlobExtraction e = run(extractor, img);
  ASSERT_EQ(e.blobs.size(), 8U);
  const acq::CameraFrame sent = to_camera_frame(e, 1, 0x12345678U, 6);
  EXPECT_EQ(sent.flags, 0U);

  std::byte bytes[acq::kMaxFrameBytes];
  const std::size_t n = acq::encode_frame(sent, bytes);
  ASSERT_EQ(n, acq::encoded_size(8));
  std::vector<acq::CameraFrame> received;
  acq::FrameDecoder decoder([&](const acq::CameraFrame& f) { received.push_back(f); });
  decoder.feed({bytes, n});
  ASSERT_EQ(received.size(), 1U);
  const acq::CameraFrame& got = received[0];
  EXPECT_EQ(got.camera_id, 1U);
  EXPECT_EQ(got.frame_counter, 0x12345678U);
  EXPECT_EQ(got.trigger_index, 6U);
  EXPECT_EQ(got.flags, 0U);
  ASSERT_EQ(got.blob_count, 8U);
  // Rounding to the nearest 1/64 px: within 1/128 px of the double centroid (plus the float it passes through,
  // < 4e-5 px at 640 px).
  const double tolerance = acq::kPixelsPerCount / 2 + 4e-5;
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(got.blobs[i].x_px, e.blobs[i].x_px, tolerance) << i;
    EXPECT_NEAR(got.blobs[i].y_px, e.blobs[i].y_px, tolerance) << i;
    EXPECT_EQ(got.blobs[i].area_px, static_cast<float>(e.blobs[i].area_px)) << i;
    // On the 1/64 px grid.
    EXPECT_EQ(got.blobs[i].x_px * 64.0F, std::round(got.blobs[i].x_px * 64.0F));
  }
}

TEST(BlobExtractor, BadConfigurationIsRefusedNamingKeyValueAndBound) {
  RSMS_VERIFIES("LLR-CAM-005");
  const auto why = [](auto change) {
    BlobExtractorConfig c;
    change(c);
    return validate(c);
  };
  EXPECT_EQ(validate({}), "");
  EXPECT_EQ(why([](auto& c) { c.threshold = 0; }), "threshold = 0 is outside 1..255");
  EXPECT_EQ(why([](auto& c) { c.threshold = 256; }), "threshold = 256 is outside 1..255");
  EXPECT_EQ(why([](auto& c) { c.min_area_px = 0; }), "min_area_px = 0 is below 1");
  EXPECT_EQ(why([](auto& c) { c.max_area_px = 10; }), "max_area_px = 10 is below min_area_px = 20");
  EXPECT_EQ(why([](auto& c) { c.connectivity = 6; }), "connectivity = 6 is neither 4 nor 8");
  EXPECT_EQ(why([](auto& c) { c.saturation_level = 110; }),
            "saturation_level = 110 is outside 111..255 (above threshold = 110)");
  EXPECT_EQ(why([](auto& c) { c.saturation_level = 256; }),
            "saturation_level = 256 is outside 111..255 (above threshold = 110)");
  EXPECT_EQ(why([](auto& c) { c.saturation_fraction = 0.0; }), "saturation_fraction = 0 is outside (0, 1]");
  EXPECT_EQ(why([](auto& c) { c.saturation_fraction = 1.5; }), "saturation_fraction = 1.5 is outside (0, 1]");
  EXPECT_EQ(why([](auto& c) { c.saturation_fraction = std::nan(""); }), "saturation_fraction = nan is outside (0, 1]");
  EXPECT_EQ(why([](auto& c) { c.max_width_px = 1025; }),
            "max_width_px = 1025 is outside 1..1024 (the camera link's 10.6 fixed-point range)");
  EXPECT_EQ(why([](auto& c) { c.max_height_px = 0; }),
            "max_height_px = 0 is outside 1..1024 (the camera link's 10.6 fixed-point range)");

  BlobExtractorConfig bad;
  bad.threshold = 0;
  try {
    BlobExtractor extractor(bad);
    ADD_FAILURE() << "constructed with a bad config";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "BlobExtractorConfig: threshold = 0 is outside 1..255");
  }

  // Images the buffers were not sized for are refused, not overrun.
  BlobExtractor extractor({});
  const std::vector<std::uint8_t> pixels(1024 * 481, 220);
  const auto message = [&](int w, int h, std::ptrdiff_t stride, const std::uint8_t* p) {
    try {
      extractor.extract(p, w, h, stride);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(641, 480, 1024, pixels.data()), "BlobExtractor::extract: width = 641 is outside 0..max_width_px");
  EXPECT_EQ(message(640, 481, 1024, pixels.data()), "BlobExtractor::extract: height = 481 is outside 0..max_height_px");
  EXPECT_EQ(message(640, 480, 639, pixels.data()), "BlobExtractor::extract: stride = 639 is below the width");
  EXPECT_EQ(message(640, 480, 640, nullptr), "BlobExtractor::extract: pixels is null for a non-empty image");
  EXPECT_EQ(message(640, 480, 640, pixels.data()), "accepted");
}

TEST(BlobExtractor, EmptyAndAllWhiteImagesGiveNoBlobs) {
  RSMS_VERIFIES("LLR-CAM-001", "LLR-CAM-003");
  BlobExtractor extractor({});
  const BlobExtraction none = extractor.extract(nullptr, 0, 0, 0);
  EXPECT_TRUE(none.blobs.empty());
  EXPECT_EQ(none.components, 0U);
  EXPECT_FALSE(none.overexposed);

  const cv::Mat white(kHeight, kWidth, CV_8UC1, cv::Scalar(220));
  const BlobExtraction e = run(extractor, white);
  EXPECT_EQ(e.components, 0U);
  EXPECT_EQ(e.runs, 0U);
  EXPECT_EQ(e.saturated_pixels, 0U);
  const acq::CameraFrame f = to_camera_frame(e, 0, 5, 2);
  EXPECT_EQ(f.blob_count, 0U);
  EXPECT_EQ(f.flags, 0U);

  const cv::Mat sun(kHeight, kWidth, CV_8UC1, cv::Scalar(255));
  const BlobExtraction s = run(extractor, sun);
  EXPECT_EQ(s.components, 0U);
  EXPECT_EQ(s.saturated_pixels, static_cast<std::uint64_t>(kWidth) * kHeight);
  EXPECT_TRUE(s.overexposed);
  EXPECT_EQ(to_camera_frame(s, 0, 5, 2).flags, acq::kFlagOverexposed);
}

TEST(BlobExtractor, AllDarkImageIsOneComponentCentredOnTheImage) {
  RSMS_VERIFIES("LLR-CAM-001", "LLR-CAM-002", "LLR-CAM-004");
  const cv::Mat dark(kHeight, kWidth, CV_8UC1, cv::Scalar(5));
  BlobExtractor extractor({});  // max_area_px 5000: the whole image is not a disk
  const BlobExtraction rejected = run(extractor, dark);
  EXPECT_EQ(rejected.components, 1U);
  EXPECT_EQ(rejected.runs, static_cast<std::size_t>(kHeight));
  EXPECT_TRUE(rejected.blobs.empty());

  BlobExtractor all(keep_all());
  const BlobExtraction e = run(all, dark);
  ASSERT_EQ(e.blobs.size(), 1U);
  EXPECT_EQ(e.blobs[0].area_px, static_cast<std::uint32_t>(kWidth * kHeight));
  EXPECT_EQ(e.blobs[0].x_px, (kWidth - 1) / 2.0);
  EXPECT_EQ(e.blobs[0].y_px, (kHeight - 1) / 2.0);
  expect_same_as_opencv(e, dark, kThreshold, 8);
  // The wire area saturates at 65535 (a blob no disk could be).
  std::byte bytes[acq::kMaxFrameBytes];
  const std::size_t n = acq::encode_frame(to_camera_frame(e, 0, 0, 0), bytes);
  acq::CameraFrame got;
  acq::FrameDecoder decoder([&](const acq::CameraFrame& f) { got = f; });
  decoder.feed({bytes, n});
  ASSERT_EQ(got.blob_count, 1U);
  EXPECT_EQ(got.blobs[0].area_px, 65535.0F);
}

TEST(BlobExtractor, ExtractAndFrameAllocateNothingPerImage) {
  RSMS_VERIFIES("LLR-CAM-006");
  // Worst cases for the buffers too: every other pixel dark (the most runs and components an image can have).
  cv::Mat checker(kHeight, kWidth, CV_8UC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) checker.at<std::uint8_t>(y, x) = (x + y) % 2 == 0 ? 0 : 255;
  }
  const cv::Mat images[] = {target_image(9), checker, cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(0))};
  BlobExtractor four(keep_all(4, 640));
  BlobExtractor eight(keep_all(8, 640));
  std::size_t blobs = 0;
  const std::size_t before = rsms::test::allocation_count();
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (const cv::Mat& img : images) {
      for (BlobExtractor* extractor : {&four, &eight}) {
        const BlobExtraction e = run(*extractor, img);
        blobs += to_camera_frame(e, 0, 0, 0).blob_count + e.components;
      }
    }
  }
  EXPECT_EQ(rsms::test::allocation_count(), before);
  EXPECT_GT(blobs, 0U);
  // The checkerboard is 640 * 480 / 2 single-pixel components with 4-connectivity.
  EXPECT_EQ(run(four, checker).components, static_cast<std::size_t>(kWidth * kHeight / 2));
  EXPECT_EQ(run(eight, checker).components, 1U);
}

}  // namespace
