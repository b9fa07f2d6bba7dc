# simulation: ground-side virtual rig (see ../shared/design/ARCHITECTURE.md §3). Never linked by airborne code.
rsms_add_library(rsms_simulation
  SOURCES table3_poses.cpp virtual_installation.cpp centroid_projector.cpp accuracy_campaign.cpp
  DEPS rsms_estimation opencv_core Eigen3::Eigen)
target_compile_definitions(rsms_simulation PRIVATE
  RSMS_VIRTUAL_RIG_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/virtual_rig.yaml")

# The virtual rotor: trimmed-flight blade motion and the azimuth over a speed profile (1/rev pulses).
rsms_add_library(rsms_rotor_model SOURCES rotor_model.cpp DEPS Eigen3::Eigen)
