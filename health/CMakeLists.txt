# health: watchdogs and monitors (airborne). The pure parts (window assessment with hysteresis, keyed pings,
# arrival watchdogs, rate monitors, bus monitors, the event log, and the assessor that judges with them all) and
# the component that runs the assessor on a strand and publishes HealthStatus (`rsms run`, `rsms health`).
rsms_add_library(rsms_health SOURCES window_health.cpp writer_liveliness.cpp ping_watchdog.cpp arrival_watchdog.cpp
                 rate_monitors.cpp bus_monitor.cpp event_log.cpp external_watchdog.cpp health_assessor.cpp DEPS)
# libsystemd (libsystemd-dev): sd_notify for the systemd service watchdog (systemd_watchdog.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
rsms_add_library(rsms_health_component SOURCES health_component.cpp systemd_watchdog.cpp
                 DEPS rsms_health rsms_platform_dds rsms_platform_runtime PkgConfig::LIBSYSTEMD)
# The configuration of the health monitoring: every key with unit, default, bounds (YAML through platform/config: one
# way to declare and report a key in every configuration file).
rsms_add_library(rsms_health_config SOURCES health_config.cpp DEPS rsms_health_component rsms_platform_config)
# The acquisition component's counters as the health component's fast signal (rsms run, rsms acquisition).
rsms_add_library(rsms_health_acquisition SOURCES acquisition_reader.cpp
                 DEPS rsms_health_component rsms_acquisition_component)
