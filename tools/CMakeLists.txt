# Ground tools: the rsms command line. The only place that wires everything together.
# The source revision goes into SessionConfiguration (what a recording was made with): tools/run, tools/rsms.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE rsms_revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rsms_revision)
  set(rsms_revision unknown)
endif()
add_subdirectory(json)  # rsms_json: JSON output of the ground tools (nlohmann-json)
add_subdirectory(pai)
add_subdirectory(run)
add_subdirectory(recording)
add_subdirectory(calibration)
add_subdirectory(netlab)
add_subdirectory(campaign)
add_subdirectory(view)
add_subdirectory(rsms)
