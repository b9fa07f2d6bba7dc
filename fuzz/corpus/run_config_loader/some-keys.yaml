%YAML:1.0
---
rpm: 440.5
byte_error_rate: 1e-3
drop_rate: 0.01
seed: 42
blade_id: 3
pattern: C
