# libFuzzer targets. Clang only (-fsanitize=fuzzer); Debian 12: packages clang and libclang-rt-14-dev.
# Configure a separate build tree:  CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DRSMS_FUZZ=ON
# Run for a bounded time:           fuzz/run_frame_decoder_fuzz.sh [SECONDS] [BUILD_DIR]
option(RSMS_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT RSMS_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "RSMS_FUZZ needs clang (found ${CMAKE_CXX_COMPILER_ID}); fuzz targets are not built")
  return()
endif()

# The decoder sources are compiled into the fuzzer itself so that they carry the coverage instrumentation.
add_executable(frame_decoder_fuzz frame_decoder_fuzz.cpp ${PROJECT_SOURCE_DIR}/components/acquisition/frame_codec.cpp
                                  ${PROJECT_SOURCE_DIR}/components/acquisition/crc16.cpp)
target_include_directories(frame_decoder_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(frame_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
target_link_options(frame_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(frame_decoder_fuzz PRIVATE rsms_project_options)
