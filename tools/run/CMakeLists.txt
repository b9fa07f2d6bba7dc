# The main job's wiring (ground side): the virtual rig's hardware around the real acquisition, and the run
# configuration.
rsms_add_library(rsms_run SOURCES simulated_acquisition.cpp run_config.cpp
                 DEPS rsms_acquisition_component rsms_simulated_cameras rsms_simulation rsms_estimation)
