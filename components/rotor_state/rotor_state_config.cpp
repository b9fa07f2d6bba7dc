#include "components/rotor_state/rotor_state_config.hpp"

#include <array>
#include <cmath>

#include "platform/config/yaml_file.hpp"

namespace rsms::rotor_state {

namespace {

using config::Parameter;

// The defaults are tuned on the tests' flights (tests/components/rotor_state, docs/README.md "Tuning"): trimmed
// flight at 7 and 61 triggers per revolution, a 1 deg cyclic step, a 1 %/s rpm ramp.
constexpr std::array kParameters{
    Parameter{"harmonics", "harmonics", 2.0, 1.0, 4.0,
              "H: the harmonics of each blade angle's model (the mean and H cosine/sine pairs)", true},
    Parameter{"flap_process_noise", "deg^2/s^3", 0.01, 1e-6, 1e4,
              "q of flap: spectral density of the white acceleration of each harmonic coefficient"},
    Parameter{"lag_process_noise", "deg^2/s^3", 0.01, 1e-6, 1e4, "q of lag (as flap_process_noise)"},
    Parameter{"pitch_process_noise", "deg^2/s^3", 0.01, 1e-6, 1e4, "q of pitch (as flap_process_noise)"},
    Parameter{"flap_model_sigma", "deg", 0.01, 0.0, 1.0,
              "added in quadrature to each sample's own flap 1-sigma: what the model does not hold (higher "
              "harmonics, vibration)"},
    Parameter{"lag_model_sigma", "deg", 0.01, 0.0, 1.0, "as flap_model_sigma, for lag"},
    Parameter{"pitch_model_sigma", "deg", 0.01, 0.0, 1.0, "as flap_model_sigma, for pitch"},
    Parameter{"initial_sigma", "deg", 20.0, 0.1, 90.0, "prior 1-sigma of each coefficient before the first sample"},
    Parameter{"initial_rate_sigma", "deg/s", 10.0, 0.1, 1000.0,
              "prior 1-sigma of each coefficient's rate before the first sample"},
    Parameter{"gate_chi2", "chi2", 25.0, 1.0, 1000.0,
              "a usable sample whose joint innovation (3 angles, chi-square with 3 degrees of freedom) exceeds this "
              "is gated out and counted (25: 1.5e-5 of good samples)"},
    Parameter{"reacquire_samples", "samples", 3.0, 2.0, 8.0,
              "this many gated among the last 2 n - 1 usable samples are a real change, not a spike: the filter "
              "opens up and takes them",
              true},
    Parameter{"reacquire_sigma", "deg", 2.0, 0.01, 30.0,
              "1-sigma added to every coefficient when the filter reacquires"},
    Parameter{"max_usable_sigma", "deg", 0.125, 0.001, 10.0,
              "a RotorState whose x_0, x_1c or x_1s of any angle has a larger 1-sigma is INVALID (0.125: 4 sigma "
              "within the 0.5 deg accuracy requirement)"},
    Parameter{"max_coast", "s", 1.0, 0.001, 60.0,
              "a RotorState whose filter has taken no sample for longer is INVALID, whatever its sigma"},
};

}  // namespace

std::span<const Parameter> rotor_state_parameters() { return kParameters; }

RotorStateConfig::RotorStateConfig()
    : values_(kParameters, config::ParameterWording{"is not a rotor-state parameter"}) {}

RotorStateStageOptions RotorStateConfig::stage_options(int blade_count, std::uint16_t blade_id) const {
  RotorStateStageOptions o;
  o.blade_count = blade_count;
  o.blade_id = blade_id;
  o.max_usable_sigma_deg = get("max_usable_sigma");
  o.max_coast_s = get("max_coast");
  return o;
}

BladeFilterParameters RotorStateConfig::filter_parameters() const {
  BladeFilterParameters p;
  p.harmonics = static_cast<int>(get("harmonics"));
  p.process_noise_deg2_s3 = {get("flap_process_noise"), get("lag_process_noise"), get("pitch_process_noise")};
  p.model_sigma_deg = {get("flap_model_sigma"), get("lag_model_sigma"), get("pitch_model_sigma")};
  p.initial_sigma_deg = get("initial_sigma");
  p.initial_rate_sigma_deg_s = get("initial_rate_sigma");
  p.gate_chi2 = get("gate_chi2");
  p.reacquire_samples = static_cast<int>(get("reacquire_samples"));
  p.reacquire_sigma_deg = get("reacquire_sigma");
  return p;
}

RotorStateConfig load_rotor_state_config(const std::string& path) {
  RotorStateConfig config;
  config.values_.load(config::YamlFile(path));
  return config;
}

}  // namespace rsms::rotor_state
