# The main job's wiring (ground side): the virtual rig's hardware around the real acquisition, and the run
# configuration.
rsms_add_library(rsms_run SOURCES simulated_acquisition.cpp run_config.cpp
                 DEPS rsms_acquisition_component rsms_simulated_cameras rsms_simulation rsms_estimation)

# The session's SessionConfiguration publication (rsms run, rsms campaign).
rsms_add_library(rsms_session_publisher SOURCES session_publisher.cpp
                 DEPS rsms_run rsms_platform_dds rsms_idl rsms_estimation rsms_simulation)
target_compile_definitions(rsms_session_publisher PRIVATE RSMS_VERSION="${PROJECT_VERSION}"
                           RSMS_SOURCE_REVISION="${rsms_revision}")

# Health on a thread of its own, and the watchdogs of a one-process chain (rsms run, rsms campaign).
rsms_add_library(rsms_health_thread SOURCES health_thread.cpp
                 DEPS rsms_run rsms_health_component rsms_health_acquisition rsms_platform_runtime Threads::Threads)

# The rig's rotor of B blades: each blade's motion at its azimuth, with the dissimilarity (issue 18 item 2).
rsms_add_library(rsms_rotor_blades SOURCES rotor_blades.cpp DEPS rsms_rotor_model)
