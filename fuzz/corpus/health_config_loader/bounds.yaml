%YAML:1.0
---
window_s: 2.5e+0
hysteresis_fraction: 0.95
min_records: 100000
