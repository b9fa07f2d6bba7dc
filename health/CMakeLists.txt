# health: watchdogs and monitors (airborne). Today: the interim window assessment and the component that runs it
# on a strand and publishes HealthStatus (`rsms run`, `rsms health`).
rsms_add_library(rsms_health SOURCES window_health.cpp writer_liveliness.cpp DEPS)
rsms_add_library(rsms_health_component SOURCES health_component.cpp
                 DEPS rsms_health rsms_platform_dds rsms_platform_runtime)
# The configuration of the health monitoring: every key with unit, default, bounds (YAML through the estimation
# library's FileStorage reader: one way to report a bad key in every configuration file).
rsms_add_library(rsms_health_config SOURCES health_config.cpp DEPS rsms_health_component rsms_estimation)
