# rsms_simulation_tests: the virtual rig (installation, Table 3, centroid projector).
rsms_add_test(rsms_simulation_tests
  SOURCES virtual_rig_test.cpp virtual_rig_config_test.cpp centroid_projector_test.cpp accuracy_verdict_test.cpp
  DEPS rsms_simulation rsms_estimation)
target_compile_definitions(rsms_simulation_tests PRIVATE
  RSMS_VIRTUAL_RIG_FILE="${PROJECT_SOURCE_DIR}/simulation/config/virtual_rig.yaml"
  RSMS_SIMULATION_DOCS="${PROJECT_SOURCE_DIR}/simulation/docs/README.md")
rsms_add_test(rsms_rotor_model_tests SOURCES rotor_model_test.cpp DEPS rsms_rotor_model)
rsms_add_test(rsms_simulated_camera_tests SOURCES simulated_camera_test.cpp DEPS rsms_simulated_cameras)
rsms_add_test(rsms_image_renderer_tests
  SOURCES chessboard_renderer_test.cpp image_renderer_test.cpp render_config_test.cpp
  DEPS rsms_image_renderer opencv_calib3d opencv_imgproc)
target_compile_definitions(rsms_image_renderer_tests PRIVATE
  RSMS_RENDER_FILE="${PROJECT_SOURCE_DIR}/simulation/config/render.yaml"
  RSMS_RENDERING_DOCS="${PROJECT_SOURCE_DIR}/simulation/docs/rendering.md")
rsms_add_test(rsms_rendered_blob_source_tests SOURCES rendered_blob_source_test.cpp DEPS rsms_rendered_cameras rsms_simulation)

# The fault campaign's plan file and the sunlight positions at centroid level (LLR-CMP-001, LLR-CMP-003).
rsms_add_test(rsms_fault_plan_tests SOURCES fault_plan_test.cpp sun_glare_test.cpp DEPS rsms_fault_plan rsms_simulation)
target_compile_definitions(rsms_fault_plan_tests PRIVATE
  RSMS_DEFAULT_FAULTS="${PROJECT_SOURCE_DIR}/simulation/config/fault_campaign.yaml")
