# Test binaries: one per area, each registered with CTest test by test (gtest_discover_tests).
# Every TEST names its requirements with RSMS_VERIFIES (tests/support/requirement_tag.hpp).
include(GoogleTest)

add_library(rsms_test_support STATIC support/requirement_tag.cpp support/subprocess.cpp support/notify_socket.cpp)
target_include_directories(rsms_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# nlohmann-json: tests read the JSON they check as values (support/json_files.hpp).
target_link_libraries(rsms_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json PRIVATE rsms_project_options)

# Every gtest case writes its XML (with the requirements it verifies) into build/test-results/; the
# requirement checker reads them after the last test (CTest fixture rsms_results).
set(RSMS_TEST_RESULTS_DIR ${CMAKE_BINARY_DIR}/test-results)

# rsms_add_test(name SOURCES ... DEPS ...): a gtest binary of the project's.
function(rsms_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} rsms_test_support GTest::gmock GTest::gtest_main
                        rsms_project_options)
  # One XML file per test case (XML_OUTPUT_DIR): with GTEST_OUTPUT=xml:DIR/ parallel cases of one binary raced
  # for the same numbered file name and one overwrote the other's XML with a shorter one (junk after the end).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 XML_OUTPUT_DIR ${RSMS_TEST_RESULTS_DIR}
    PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED rsms_results SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

# The requirement checker: on the sources and data (a test of its own), and on the XML of this run (last).
set(checker ${PROJECT_SOURCE_DIR}/certification/tools/check_requirements.py)
add_test(NAME requirements.results_cleared COMMAND ${CMAKE_COMMAND} -E rm -rf ${RSMS_TEST_RESULTS_DIR})
set_tests_properties(requirements.results_cleared PROPERTIES FIXTURES_SETUP rsms_results)
add_test(NAME requirements.sources_and_data COMMAND ${Python3_EXECUTABLE} ${checker} --root ${PROJECT_SOURCE_DIR})
# A tag claims no more than its test asserts: a test of a looser angle bound than its requirement's fails the run
# (LLR-CERT-015; the candidates it lists for review: certification/tools/check_tag_claims.py without --quiet).
add_test(NAME requirements.tag_claims
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/certification/tools/check_tag_claims.py
                 --root ${PROJECT_SOURCE_DIR} --quiet)
add_test(NAME requirements.recorded_in_results
         COMMAND ${Python3_EXECUTABLE} ${checker} --root ${PROJECT_SOURCE_DIR} --results ${RSMS_TEST_RESULTS_DIR} --quiet)
set_tests_properties(requirements.recorded_in_results PROPERTIES FIXTURES_CLEANUP rsms_results)
# The trace tool on the same results, strict: a requirement without a test, a test without a requirement or a
# failing test fails the run (certification/docs/README.md). Its report of this run: build/test-results-trace/.
add_test(NAME requirements.traced_to_results
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/certification/tools/trace_matrix.py --strict
                 --root ${PROJECT_SOURCE_DIR} --results ${RSMS_TEST_RESULTS_DIR} --build ${CMAKE_BINARY_DIR}
                 --out ${CMAKE_BINARY_DIR}/test-results-trace)
set_tests_properties(requirements.traced_to_results PROPERTIES FIXTURES_CLEANUP rsms_results)

add_subdirectory(idl)
add_subdirectory(tools)
add_subdirectory(certification)
add_subdirectory(layering)
add_subdirectory(platform/dds)
add_subdirectory(health)
add_subdirectory(integration/bus_loss)
add_subdirectory(integration/cyclone)
add_subdirectory(integration/failover)
add_subdirectory(integration/multihost)
add_subdirectory(integration/processes)
add_subdirectory(integration/security)
add_subdirectory(components/acquisition)
add_subdirectory(components/estimation)
add_subdirectory(components/matching)
add_subdirectory(components/estimation_stage)
add_subdirectory(components/estimation_component)
add_subdirectory(components/smart_camera)
add_subdirectory(simulation)
add_subdirectory(platform/links)
add_subdirectory(platform/config)
add_subdirectory(flight)
add_subdirectory(platform/runtime)
add_subdirectory(packaging)
add_subdirectory(components/rotor_state)
add_subdirectory(tools/recording)
add_subdirectory(tools/calibration)
if(RSMS_BUILD_BENCH)
  add_subdirectory(bench)  # runs the latency tool of bench/ (rsms_e2e_latency)
endif()
