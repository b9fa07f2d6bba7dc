# rsms_smart_camera: the smart camera's firmware model (image -> blobs -> camera link frame). Standard C++ and
# SSE2 only (the code an embedded camera would run); no OpenCV. See docs/smart-camera.md.
rsms_add_library(rsms_smart_camera SOURCES blob_extractor.cpp DEPS rsms_acquisition)
