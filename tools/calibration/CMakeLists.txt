# rsms_calibration: ground tool. Zhang stereo calibration from chessboard views and the registration of the
# pair in the hub frame from target views at known fixture poses (issue 4 item 4).
rsms_add_library(rsms_calibration SOURCES stereo_calibration.cpp hub_registration.cpp fixture_file.cpp
  DEPS rsms_camera_blobs rsms_estimation opencv_calib3d opencv_imgcodecs opencv_imgproc opencv_core Eigen3::Eigen)
# The virtual rig calibrating itself from rendered chessboard and fixture views (ground side).
rsms_add_library(rsms_virtual_calibration SOURCES virtual_rig_calibration.cpp
  DEPS rsms_calibration rsms_image_renderer rsms_camera_blobs rsms_simulation opencv_imgcodecs)
