#pragma once
// A projected stereo sample of the virtual rig as the acquisition would publish it: StereoCentroids with both
// cameras received and every blob in float pixels, as on the wire. Identity fields are the caller's to set.
#include "rsms_idl/StereoCentroids.h"
#include "simulation/centroid_projector.hpp"

namespace rsms::test {

inline void to_wire(const rsms::simulation::CameraBlobs& camera, rsms::CameraCentroids& out) {
  out.received(true);
  for (const auto& b : camera.blobs) {
    rsms::Blob w;
    w.x_px(static_cast<float>(b.uv.x()));
    w.y_px(static_cast<float>(b.uv.y()));
    w.area_px(static_cast<float>(b.area_px));
    out.blobs().push_back(w);
  }
}

inline rsms::StereoCentroids to_wire_centroids(const rsms::simulation::SimulatedSample& sample) {
  rsms::StereoCentroids c;
  c.triggers_per_rev(7);
  c.complete(true);
  to_wire(sample.left, c.left());
  to_wire(sample.right, c.right());
  return c;
}

}  // namespace rsms::test
