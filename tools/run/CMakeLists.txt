# The main job's wiring (ground side): the virtual rig's hardware around the real acquisition, and the run
# configuration.
rsms_add_library(rsms_run SOURCES simulated_acquisition.cpp run_config.cpp
                 DEPS rsms_acquisition_component rsms_simulated_cameras rsms_simulation rsms_estimation)

# The session's SessionConfiguration publication (rsms run, rsms campaign).
rsms_add_library(rsms_session_publisher SOURCES session_publisher.cpp
                 DEPS rsms_run rsms_platform_dds rsms_idl rsms_estimation rsms_simulation)
target_compile_definitions(rsms_session_publisher PRIVATE RSMS_VERSION="${PROJECT_VERSION}"
                           RSMS_SOURCE_REVISION="${rsms_revision}")
