%YAML:1.0
---
window_s: 1
loss_degraded_fraction: 0.01
loss_failed_fraction: 0.5
hysteresis_fraction: 0.5
min_records: 1
