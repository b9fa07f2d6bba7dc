# The command-line framework (option parsing, exit codes) is a small library; the executable holds the
# subcommand table and one cmd_<name>.cpp per subcommand.
rsms_add_library(rsms_cli_framework SOURCES command_line.cpp DEPS Boost::program_options)

add_executable(rsms main.cpp subcommands.cpp cmd_help.cpp cmd_accuracy.cpp cmd_estimate.cpp
  cmd_pai.cpp cmd_estimation.cpp cmd_run.cpp)
# The revision is compiled into one file only (tools/run/session_publisher.cpp): as a definition of every rsms
# source it made each commit recompile all of them, twice in CI (normal and ASan).
target_compile_definitions(rsms PRIVATE RSMS_VERSION="${PROJECT_VERSION}")
target_link_libraries(rsms PRIVATE rsms_cli_framework rsms_simulation rsms_estimation rsms_project_options
  rsms_pai rsms_platform_dds rsms_platform_runtime rsms_estimation_component
  rsms_run rsms_session_publisher rsms_health_thread rsms_health rsms_json)
set_target_properties(rsms PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_sources(rsms PRIVATE cmd_record.cpp cmd_replay.cpp cmd_replay_reprocess.cpp cmd_export.cpp)  # recorder
target_link_libraries(rsms PRIVATE rsms_recording)  # record, replay, export
target_sources(rsms PRIVATE cmd_info.cpp cmd_topic.cpp)  # info FILE, topic list|echo|hz (tools/docs/inspect.md)
target_sources(rsms PRIVATE cmd_acquisition.cpp)  # acquisition --simulate
target_link_libraries(rsms PRIVATE rsms_acquisition_component rsms_simulated_cameras rsms_rendered_cameras rsms_run)  # acquisition
target_sources(rsms PRIVATE cmd_calibrate.cpp)  # calibrate: Zhang stereo calibration + hub registration
target_link_libraries(rsms PRIVATE rsms_calibration)
target_sources(rsms PRIVATE cmd_accuracy_images.cpp error_plot.cpp)  # accuracy --mode images, --plot
target_link_libraries(rsms PRIVATE rsms_virtual_calibration rsms_image_campaign rsms_camera_blobs opencv_imgcodecs)
target_sources(rsms PRIVATE cmd_render.cpp)  # render: a stereo pair of target images
target_link_libraries(rsms PRIVATE rsms_image_renderer opencv_imgcodecs)
target_sources(rsms PRIVATE cmd_health.cpp)  # health: the health component in its own process
target_link_libraries(rsms PRIVATE rsms_health_component rsms_health_config)  # health, run
target_link_libraries(rsms PRIVATE rsms_rotor_state_component rsms_rotor_state_config)  # run: RotorState
target_sources(rsms PRIVATE dds_options.cpp)  # --domain, --partition, --secure of every command on the bus
target_sources(rsms PRIVATE realtime_option.cpp)  # --realtime of the airborne commands
target_sources(rsms PRIVATE cmd_campaign.cpp)  # campaign: the fault campaign on the virtual rig
target_link_libraries(rsms PRIVATE rsms_campaign)
install(TARGETS rsms RUNTIME DESTINATION bin)  # the data it reads: share/rsms/ (platform/runtime/data_paths.hpp)
target_sources(rsms PRIVATE cmd_view.cpp)  # view: the live view in a browser (tools/view)
target_link_libraries(rsms PRIVATE rsms_view)
