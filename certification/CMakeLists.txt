# The certification package (certification/docs/README.md): `cmake --build build --target certification`
# configures, builds and tests an instrumented build in build/coverage, measures coverage, runs the campaigns
# with this build's rsms and writes the trace, the test report and trace-summary.json into
# build/certification/. Not part of the test command: it takes tens of minutes (the documented run time).
set(RSMS_COVERAGE_BUILD_DIR ${CMAKE_BINARY_DIR}/coverage CACHE PATH
    "Build folder of the instrumented build the certification target makes")
add_custom_target(certification
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_package.py
          --source ${PROJECT_SOURCE_DIR} --build ${CMAKE_BINARY_DIR} --rsms $<TARGET_FILE:rsms>
          --coverage-build ${RSMS_COVERAGE_BUILD_DIR} --out ${CMAKE_BINARY_DIR}/certification
  DEPENDS rsms
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  USES_TERMINAL
  VERBATIM
  COMMENT "certification package: coverage build, whole test suite, campaigns, trace and report")
