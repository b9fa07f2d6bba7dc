cmake_minimum_required(VERSION 3.25)
project(rsms VERSION 0.1.0 DESCRIPTION "Rotor State Measurement System" LANGUAGES C CXX)

# Why: one place sets the language level, warnings and optional sanitizers for all project code.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RSMS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RSMS_BUILD_TESTS "Build the test suite" ON)
option(RSMS_BUILD_BENCH "Build the benchmarks" ON)
option(RSMS_CLANG_TIDY "Run clang-tidy (.clang-tidy) on project code while compiling" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(cmake/RsmsCompileOptions.cmake)
include(cmake/RsmsDataFiles.cmake)  # rsms_data_file: data found beside the executable, installed in share/rsms

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc calib3d features2d imgcodecs)
find_package(yaml-cpp 0.7 REQUIRED)  # configuration files (platform/config): libyaml-cpp-dev
find_package(nlohmann_json 3.11 REQUIRED)  # JSON in ground tools and tests only: nlohmann-json3-dev
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
if(RSMS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(RSMS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Airborne code: reviewed by the certification authority. Never includes simulation/ or tools/.
add_subdirectory(idl)
add_subdirectory(platform)
add_subdirectory(components)
add_subdirectory(health)
# The flight computer's composition: the deployment file and rsms-flight, above components and health.
add_subdirectory(flight)

# Ground code: the simulator, the command line, benchmarks and the evidence package.
add_subdirectory(simulation)
add_subdirectory(tools)
add_subdirectory(certification)
add_subdirectory(packaging)  # install: man pages, docs, systemd units; cpack -G DEB

if(RSMS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RSMS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)  # libFuzzer targets, only with -DRSMS_FUZZ=ON and clang

# The layering rule: no airborne target links a ground one (the include side: certification/tools/check_layering.py).
include(cmake/RsmsLayering.cmake)
rsms_check_layering(AIRBORNE components platform health idl flight GROUND tools simulation bench tests fuzz)
