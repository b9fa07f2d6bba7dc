# rsms_calibration_tests: Zhang calibration on real photographs (OpenCV's stereo sample pairs, package
# opencv-doc) and on rendered chessboards of the virtual rig; hub registration (issue 4 item 4).
rsms_add_test(rsms_calibration_tests SOURCES stereo_calibration_test.cpp hub_registration_test.cpp
  virtual_rig_calibration_test.cpp DEPS rsms_calibration rsms_virtual_calibration rsms_simulation)
target_compile_definitions(rsms_calibration_tests PRIVATE
  RSMS_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
rsms_add_test(rsms_calibrate_cli_tests SOURCES calibrate_cli_test.cpp DEPS rsms_estimation)
add_dependencies(rsms_calibrate_cli_tests rsms)
target_compile_definitions(rsms_calibrate_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
  RSMS_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
