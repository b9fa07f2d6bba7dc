# The smart camera firmware model against OpenCV on synthetic target images (LLR-CAM-*).
rsms_add_test(rsms_smart_camera_tests SOURCES ../../support/allocation_counter.cpp blob_extractor_test.cpp
  DEPS rsms_smart_camera opencv_imgproc opencv_features2d)
