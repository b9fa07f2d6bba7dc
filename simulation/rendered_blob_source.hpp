#pragma once
// RenderedBlobSource: the simulated smart cameras fed from rendered images of the virtual rig (issue 5 item 5:
// "from the rendered images"). Rendering a stereo pair takes about 60 ms, twice the 28.6 ms between triggers
// at 293 rpm and N = 7, so the images are rendered once, at start: in trimmed flight the blade pose is a
// function of the azimuth alone, so each trigger index k gets the pair rendered at its nominal azimuth psi_k
// (with `frames` noise and vibration draws, used in turn revolution by revolution), and each image goes
// through the smart-camera firmware model once. A trigger then sends the frame the camera made of its image:
// blobs, area and flags exactly as the firmware produced them. The pose is taken at the nominal azimuth, not
// the trigger's true one (the projected source does that): trigger timing errors do not show in these blobs.
// Ground side.
#include <array>
#include <cstdint>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_generator.hpp"
#include "components/smart_camera/blob_extractor.hpp"
#include "simulation/image_renderer.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

struct RenderedBlobSourceOptions {
  estimation::Pattern pattern = estimation::Pattern::C;
  BladeMotion motion;
  int triggers_per_rev = 7;  // N, and psi0: the trigger generator's
  double psi0_deg = 0.0;
  int frames = 4;  // noise and vibration draws per k, 1..64
  RenderOptions render;
  smart_camera::BlobExtractorConfig camera;
};

class RenderedBlobSource {
 public:
  // Renders and extracts every image now (about 60 ms per pair). Throws std::invalid_argument on bad options.
  RenderedBlobSource(const VirtualInstallation& rig, const RenderedBlobSourceOptions& options);

  // The simulation::BlobSource signature: the frame of image (k, revolution mod frames) of `camera_id`.
  void operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id, acquisition::CameraFrame& frame) const;

  int images() const { return static_cast<int>(frames_.size()) * 2; }

 private:
  int frames_per_k_;
  std::vector<std::array<acquisition::CameraFrame, 2>> frames_;  // [k * frames + f][camera]
};

}  // namespace rsms::simulation
