# rsms_estimation_tests: the measurement core's tests. One source per line so that additions do not collide.
rsms_add_test(rsms_estimation_tests
  SOURCES
    attitude_solver_test.cpp
    blade_angles_test.cpp
    calibration_file_test.cpp
    geometry_pipeline_test.cpp
    harmonics_test.cpp
    lens_model_test.cpp
    pose_uncertainty_test.cpp
    svd_vs_pseudoinverse_test.cpp
    target_file_test.cpp
    target_model_test.cpp
    triangulator_test.cpp
  DEPS
    rsms_estimation
    opencv_calib3d
)
