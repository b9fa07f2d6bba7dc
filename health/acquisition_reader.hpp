#pragma once
// The acquisition component's counters as the health component's fast signal: a reader that takes a snapshot
// of the channel and trigger counters on the acquisition's strand (read_counters) and hands it on. Kept apart
// from the health component so that health does not depend on acquisition.
#include "components/acquisition/acquisition_component.hpp"
#include "health/health_component.hpp"

namespace rsms::health {

// For HealthComponent::watch_acquisition. `acquisition` must outlive the health component's loops.
AcquisitionReader acquisition_reader(acquisition::AcquisitionComponent& acquisition);

// The snapshot of `counters` taken at `time` (pure).
AcquisitionSnapshot snapshot_of(const acquisition::AcquisitionCounters& counters, std::chrono::nanoseconds time);

}  // namespace rsms::health
