# libFuzzer targets (fuzz/README.md). Clang only (-fsanitize=fuzzer); Debian 12: packages clang and
# libclang-rt-14-dev (scripts/setup.sh). fuzz/run builds them into build-fuzz/ and runs each for a bounded time.
option(RSMS_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT RSMS_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "RSMS_FUZZ needs clang (found ${CMAKE_CXX_COMPILER_ID}); fuzz targets are not built")
  return()
endif()

# The code under test is compiled here, into the fuzz build, so that it carries libFuzzer's coverage
# instrumentation and the sanitizers (the project libraries of this tree are built without them).
set(rsms_fuzz_sanitizers -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# What several fuzzers share: the input file, platform/config's YAML reader and errors (yaml-cpp itself is the
# system library, not instrumented), the estimation library's FileStorage writer.
add_library(rsms_fuzz_support STATIC
  fuzz_input_file.cpp
  ${PROJECT_SOURCE_DIR}/platform/config/config_error.cpp
  ${PROJECT_SOURCE_DIR}/platform/config/yaml_file.cpp
  ${PROJECT_SOURCE_DIR}/platform/config/parameter_table.cpp
  ${PROJECT_SOURCE_DIR}/components/estimation/file_storage_writer.cpp
  ${PROJECT_SOURCE_DIR}/components/estimation/target_model.cpp)
target_include_directories(rsms_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rsms_fuzz_support PRIVATE -fsanitize=fuzzer-no-link ${rsms_fuzz_sanitizers})
target_link_libraries(rsms_fuzz_support PUBLIC Eigen3::Eigen opencv_core yaml-cpp PRIVATE rsms_project_options)

# rsms_add_fuzzer(name SOURCES ... [DEPS ...]): one libFuzzer executable, fuzz/<name>.cpp plus the sources
# under test.
function(rsms_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${rsms_fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE rsms_fuzz_support rsms_project_options ${ARG_DEPS})
endfunction()

rsms_add_fuzzer(frame_decoder_fuzz SOURCES ${PROJECT_SOURCE_DIR}/components/acquisition/frame_codec.cpp
                                           ${PROJECT_SOURCE_DIR}/components/acquisition/crc16.cpp)
# The trigger-unit link (components/acquisition/docs/trigger-link-icd.md); its source also holds the TG firmware
# model, hence the trigger generator.
rsms_add_fuzzer(trigger_report_decoder_fuzz
                SOURCES ${PROJECT_SOURCE_DIR}/components/acquisition/trigger_report_codec.cpp
                        ${PROJECT_SOURCE_DIR}/components/acquisition/trigger_generator.cpp
                        ${PROJECT_SOURCE_DIR}/components/acquisition/crc16.cpp)
rsms_add_fuzzer(calibration_loader_fuzz SOURCES ${PROJECT_SOURCE_DIR}/components/estimation/calibration_file.cpp)
rsms_add_fuzzer(target_loader_fuzz SOURCES ${PROJECT_SOURCE_DIR}/components/estimation/target_file.cpp)
# The run and health configurations include headers of the DDS wire types (generated at build time).
rsms_add_fuzzer(run_config_loader_fuzz SOURCES ${PROJECT_SOURCE_DIR}/tools/run/run_config.cpp DEPS rsms_idl Boost::boost)
rsms_add_fuzzer(health_config_loader_fuzz SOURCES ${PROJECT_SOURCE_DIR}/health/health_config.cpp
                DEPS rsms_idl Boost::boost)

# The targets fuzz/run builds and runs, in this order.
add_custom_target(rsms_fuzzers DEPENDS frame_decoder_fuzz trigger_report_decoder_fuzz calibration_loader_fuzz
                                       target_loader_fuzz run_config_loader_fuzz health_config_loader_fuzz)
