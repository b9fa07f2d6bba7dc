
# rsms_geometry_bench: triangulation, attitude fits, sigma and harmonics vs OpenCV/Eigen (LLR-EST-019).
add_executable(rsms_geometry_bench geometry_bench.cpp)
target_link_libraries(rsms_geometry_bench PRIVATE rsms_estimation opencv_calib3d benchmark::benchmark rsms_project_options)
add_executable(rsms_acquisition_bench acquisition_bench.cpp)
target_link_libraries(rsms_acquisition_bench PRIVATE rsms_acquisition benchmark::benchmark rsms_project_options)
# rsms_replay_bench: recording rows read and reprocessing samples per second vs bare SQLite / bare estimator (LLR-REC-011).
add_executable(rsms_replay_bench replay_bench.cpp)
target_link_libraries(rsms_replay_bench PRIVATE rsms_recording rsms_simulation benchmark::benchmark rsms_project_options)

# rsms_sample_estimation_bench: full per-sample estimation and 7-of-8 recovery vs an OpenCV-only peer (issue 3).
add_executable(rsms_sample_estimation_bench sample_estimation_bench.cpp)
target_link_libraries(rsms_sample_estimation_bench PRIVATE rsms_simulation rsms_estimation opencv_calib3d benchmark::benchmark rsms_project_options)
# rsms_acquisition_throughput: ptys -> paired StereoCentroids at 10,000 stereo frames/s on one core (LLR-ACQ-023).
add_executable(rsms_acquisition_throughput acquisition_throughput.cpp)
target_link_libraries(rsms_acquisition_throughput PRIVATE rsms_acquisition_component rsms_simulated_cameras
  rsms_estimation_stage rsms_simulation rsms_rotor_model rsms_project_options)
# rsms_blob_extraction_bench: the smart camera firmware model vs OpenCV's blob paths on one 640 x 480 target image (LLR-CAM-007).
add_executable(rsms_blob_extraction_bench blob_extraction_bench.cpp)
target_link_libraries(rsms_blob_extraction_bench PRIVATE rsms_smart_camera opencv_imgproc opencv_features2d
  benchmark::benchmark rsms_project_options)
# rsms_e2e_latency: pty bytes -> acquisition [-> estimation] -> DDS reader vs Fast DDS bare one-way, same or two processes (LLR-BENCH-001).
add_executable(rsms_e2e_latency e2e_latency.cpp)
target_link_libraries(rsms_e2e_latency PRIVATE rsms_acquisition_component rsms_estimation_component rsms_estimation_stage
  rsms_simulated_cameras rsms_platform_dds util rsms_json rsms_project_options)
# rsms_rotor_state_bench: the blade filter's update vs a plain Eigen implementation of the same equations, and the
# single-blade estimate (issue 18, LLR-ROT-031).
add_executable(rsms_rotor_state_bench rotor_state_bench.cpp)
target_link_libraries(rsms_rotor_state_bench PRIVATE rsms_rotor_state benchmark::benchmark rsms_project_options)
