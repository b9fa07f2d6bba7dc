#include "simulation/camera_blobs.hpp"

#include <stdexcept>
#include <string>

#include "components/acquisition/frame_codec.hpp"

namespace rsms::simulation {

SmartCameraOutput camera_blobs(const cv::Mat& image, smart_camera::BlobExtractor& extractor) {
  if (image.type() != CV_8UC1) {
    throw std::invalid_argument("camera_blobs: the image must be 8-bit with one channel (CV_8UC1), not type " +
                                std::to_string(image.type()));
  }
  const auto extraction =
      extractor.extract(image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step));
  const acquisition::CameraFrame frame = acquisition::quantize(smart_camera::to_camera_frame(extraction, 0, 0, 0));
  SmartCameraOutput out;
  out.flags = frame.flags;
  out.components = extraction.components;
  out.blobs.reserve(frame.blob_count);
  for (std::size_t i = 0; i < frame.blob_count; ++i) {
    estimation::Blob b;
    b.uv = {frame.blobs[i].x_px, frame.blobs[i].y_px};
    b.area_px = frame.blobs[i].area_px;
    out.blobs.push_back(b);
  }
  return out;
}

}  // namespace rsms::simulation
