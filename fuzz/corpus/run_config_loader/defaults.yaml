%YAML:1.0
---
rpm: 293
noise_px: 0.05
byte_error_rate: 0
drop_rate: 0
processing_delay_ms: 0
seed: 1
blade_id: 0
pattern: "A"
