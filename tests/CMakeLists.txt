# Test binaries: one per area, each registered with CTest test by test (gtest_discover_tests).
# Every TEST names its requirements with RSMS_VERIFIES (tests/support/requirement_tag.hpp).
include(GoogleTest)

add_library(rsms_test_support STATIC support/requirement_tag.cpp support/subprocess.cpp)
target_include_directories(rsms_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rsms_test_support PUBLIC GTest::gtest PRIVATE rsms_project_options)

# rsms_add_test(name SOURCES ... DEPS ...): a gtest binary of the project's.
function(rsms_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} rsms_test_support GTest::gmock GTest::gtest_main
                        rsms_project_options)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(idl)
add_subdirectory(tools)
add_subdirectory(certification)
