// libFuzzer target for the stereo calibration loader (LLR-BLD-003): whatever the file holds, load_calibration
// returns a model or throws ConfigError (fuzz_loader). Beyond that: a model that loads passes
// validate_stereo_model, saves, and loads back unchanged (OpenCV writes doubles with 17 significant digits).
#include "components/estimation/calibration_file.hpp"
#include "fuzz/fuzz_check.hpp"
#include "fuzz/loader_fuzz.hpp"

using namespace rsms::estimation;

namespace {
bool same(const StereoModel& a, const StereoModel& b) {
  return a.image_width == b.image_width && a.image_height == b.image_height && a.left.K == b.left.K &&
         a.left.D == b.left.D && a.right.K == b.right.K && a.right.D == b.right.D &&
         a.left_T_right.matrix() == b.left_T_right.matrix() && a.hub_T_left.matrix() == b.hub_T_left.matrix();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsms::fuzz::fuzz_loader(data, size, load_calibration,
                                 [](const StereoModel& model, rsms::fuzz::FuzzInputFile& saved) {
                                   validate_stereo_model(model, "loaded model");
                                   save_calibration(saved.path(), model);
                                   rsms::fuzz::fuzz_check(same(load_calibration(saved.path()), model),
                                                          "a loaded calibration saves and loads back unchanged");
                                 });
}
