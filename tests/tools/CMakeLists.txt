rsms_add_test(rsms_cli_tests SOURCES cli_test.cpp cli_convention_test.cpp DEPS)
add_dependencies(rsms_cli_tests rsms)
target_compile_definitions(rsms_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
                           RSMS_VERSION="${PROJECT_VERSION}")
add_subdirectory(pai)

# rsms_accuracy_cli_tests: rsms accuracy and rsms estimate run as processes on real files (LLR-CLI-010..014).
rsms_add_test(rsms_accuracy_cli_tests SOURCES accuracy_cli_test.cpp DEPS rsms_simulation rsms_estimation)
add_dependencies(rsms_accuracy_cli_tests rsms)
target_compile_definitions(rsms_accuracy_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
add_subdirectory(run)

# rsms_render_cli_tests: rsms render as a process (LLR-CLI-101).
rsms_add_test(rsms_render_cli_tests SOURCES render_cli_test.cpp DEPS opencv_imgcodecs opencv_core)
add_dependencies(rsms_render_cli_tests rsms)
target_compile_definitions(rsms_render_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")

# rsms_accuracy_images_cli_tests: rsms accuracy --mode images as a process (LLR-CLI-015..017, LLR-CAL-005).
rsms_add_test(rsms_accuracy_images_cli_tests SOURCES accuracy_images_cli_test.cpp DEPS rsms_simulation rsms_estimation)
add_dependencies(rsms_accuracy_images_cli_tests rsms)
target_compile_definitions(rsms_accuracy_images_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>")
add_subdirectory(campaign)
add_subdirectory(view)

# rsms_inspect_cli_tests: rsms info on real recordings and rsms topic list|echo|hz against real publishers
# (LLR-CLI-050..056; tools/docs/inspect.md).
rsms_add_test(rsms_inspect_cli_tests SOURCES info_cli_test.cpp topic_cli_test.cpp DEPS rsms_recording rsms_platform_dds)
add_dependencies(rsms_inspect_cli_tests rsms)
target_compile_definitions(rsms_inspect_cli_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
                           RSMS_RECORDING_DOC="${PROJECT_SOURCE_DIR}/tools/docs/recording.md")
