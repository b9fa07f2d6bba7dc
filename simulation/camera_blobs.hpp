#pragma once
// What the estimation receives from a smart camera for one image: the firmware model's blobs
// (components/smart_camera) put into a camera link frame, quantised as the link carries them (10.6 fixed
// point, area saturating at 65535), as estimation::Blob. Used wherever an image on disk or a rendered one
// stands in for a camera on the link: fixture views for the hub registration, `rsms estimate --left/--right`
// and the image-level accuracy campaign. Ground side.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "components/estimation/blob.hpp"
#include "components/smart_camera/blob_extractor.hpp"

namespace rsms::simulation {

struct SmartCameraOutput {
  std::vector<estimation::Blob> blobs;  // at most 32 (acquisition::kMaxBlobs), in the frame's order
  std::uint8_t flags = 0;               // the frame's flags (kFlagBlobsOmitted, kFlagOverexposed)
  std::size_t components = 0;           // components the camera found before its area selection
};

// `image`: 8-bit, 1 channel (CV_8UC1), at most the extractor's max size; throws std::invalid_argument
// otherwise (naming the type or size).
SmartCameraOutput camera_blobs(const cv::Mat& image, smart_camera::BlobExtractor& extractor);

}  // namespace rsms::simulation
