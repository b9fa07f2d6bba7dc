# The live view (tools/view, `rsms view`; issue 19): the decimation rule, the client queue and the view model by
# hand (LLR-VIEW-001..006); `rsms view` as a process against `rsms run` with Beast clients (LLR-VIEW-007..011);
# the page in headless Chromium (LLR-VIEW-012).
rsms_add_test(rsms_view_tests SOURCES decimation_test.cpp client_queue_test.cpp view_model_test.cpp
  DEPS rsms_view_model)
# A Beast HTTP and WebSocket client, as a browser connects (the process and browser tests).
rsms_add_library(rsms_view_test_client SOURCES beast_client.cpp DEPS Boost::boost Threads::Threads)
rsms_add_test(rsms_view_process_tests SOURCES view_process_test.cpp DEPS rsms_view_test_client)
add_dependencies(rsms_view_process_tests rsms)
target_compile_definitions(rsms_view_process_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
                           RSMS_VIEW_WEB_DIR="${PROJECT_SOURCE_DIR}/tools/view/web")
# The page in Debian's chromium, headless (installed by scripts/setup.sh); screenshots in build/view-screenshots/.
find_program(RSMS_CHROMIUM_PROGRAM NAMES chromium PATHS /usr/lib/chromium NO_DEFAULT_PATH)
if(NOT RSMS_CHROMIUM_PROGRAM)
  set(RSMS_CHROMIUM_PROGRAM /usr/lib/chromium/chromium)  # the test fails naming it when it is not there
endif()
rsms_add_test(rsms_view_browser_tests SOURCES view_browser_test.cpp DEPS rsms_view_test_client)
add_dependencies(rsms_view_browser_tests rsms)
target_compile_definitions(rsms_view_browser_tests PRIVATE RSMS_CLI_PATH="$<TARGET_FILE:rsms>"
                           RSMS_CHROMIUM="${RSMS_CHROMIUM_PROGRAM}"
                           RSMS_VIEW_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/view-screenshots")
