%YAML:1.0
drop_rate: -.0
