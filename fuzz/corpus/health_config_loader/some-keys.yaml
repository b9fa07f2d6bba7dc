window_s: 0.5
loss_degraded_fraction: 0.02
min_records: 3
