# tools/view: the live view (`rsms view`, issue 19): the HTTP + WebSocket server on the Asio runtime, the DDS
# readers feeding the view model, the decimation rule, and the page (web/), embedded into the library at build time.
set(view_web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/view.js
                   ${CMAKE_CURRENT_SOURCE_DIR}/web/view.css)
set(view_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets.cpp)
add_custom_command(OUTPUT ${view_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${view_assets_cpp} "-DINPUTS=${view_web_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${view_web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "Embedding the live view's page (tools/view/web)" VERBATIM)

# The pure part (decimation, client queue, view model): what the unit tests drive by hand.
rsms_add_library(rsms_view_model SOURCES decimation.cpp client_queue.cpp view_model.cpp
  DEPS rsms_idl rsms_platform_dds rsms_pai rsms_json)
# The shell: Beast server and DDS readers on the runtime.
rsms_add_library(rsms_view SOURCES web_server.cpp view_service.cpp ${view_assets_cpp}
  DEPS rsms_view_model rsms_platform_runtime rsms_platform_dds Threads::Threads)
# Where Debian's libjs-dygraphs puts the charting library the page uses (served by `rsms view`, never fetched).
set(RSMS_DYGRAPHS_DIR /usr/share/javascript/dygraphs CACHE PATH "libjs-dygraphs folder served by rsms view")
target_compile_definitions(rsms_view PUBLIC RSMS_DYGRAPHS_DIR="${RSMS_DYGRAPHS_DIR}")
