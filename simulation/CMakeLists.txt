# simulation: ground-side virtual rig (see ../shared/design/ARCHITECTURE.md §3). Never linked by airborne code.
rsms_add_library(rsms_simulation
  SOURCES table3_poses.cpp virtual_installation.cpp centroid_projector.cpp accuracy_campaign.cpp
  DEPS rsms_estimation rsms_platform_runtime opencv_core Eigen3::Eigen)
# The virtual rig's configurations and the default fault plan, found beside the executable (share/rsms/simulation/).
rsms_data_file(config/virtual_rig.yaml simulation/virtual_rig.yaml)
rsms_data_file(config/render.yaml simulation/render.yaml)
rsms_data_file(config/fault_campaign.yaml simulation/fault_campaign.yaml)

# The virtual rotor: trimmed-flight blade motion and the azimuth over a speed profile (1/rev pulses).
rsms_add_library(rsms_rotor_model SOURCES rotor_model.cpp DEPS Eigen3::Eigen)

# Simulated smart cameras on real pseudo-terminals, the 1/rev sensor, the projected blob source and the audit
# of the acquisition against what the cameras sent (issue 5).
rsms_add_library(rsms_simulated_cameras
  SOURCES simulated_camera.cpp rotor_pulse_source.cpp projected_blob_source.cpp acquisition_audit.cpp
  DEPS rsms_simulation rsms_rotor_model rsms_acquisition rsms_idl rsms_fault_plan Boost::boost Threads::Threads util)

# The image renderer of the virtual rig (issue 4 items 2 and 6b): chessboard views for calibration and the
# target at any blade pose, through the true camera models (docs/rendering.md).
rsms_add_library(rsms_image_renderer
  SOURCES pixel_ray_map.cpp image_sensor.cpp chessboard_renderer.cpp image_renderer.cpp
  DEPS rsms_simulation opencv_core opencv_imgproc)

# The fault campaign's plan (issue 7 item 6): faults read from a file, and the sunlight positions at centroid level.
rsms_add_library(rsms_fault_plan SOURCES fault_plan.cpp sun_glare.cpp
  DEPS rsms_image_renderer rsms_rotor_model rsms_simulation rsms_acquisition rsms_estimation opencv_core)

# What the estimation receives from a smart camera for an image (firmware model + camera link quantisation).
rsms_add_library(rsms_camera_blobs SOURCES camera_blobs.cpp DEPS rsms_smart_camera rsms_estimation opencv_core)

# The image-level accuracy campaign: Table 3 rendered, through the smart cameras, estimated (issue 4 item 5).
rsms_add_library(rsms_image_campaign SOURCES image_campaign.cpp
  DEPS rsms_image_renderer rsms_camera_blobs rsms_simulation rsms_estimation)

# Simulated smart cameras fed from rendered images (issue 5 item 5): renders once, the firmware model per image.
rsms_add_library(rsms_rendered_cameras SOURCES rendered_blob_source.cpp
  DEPS rsms_image_renderer rsms_smart_camera rsms_rotor_model rsms_acquisition rsms_simulation)
