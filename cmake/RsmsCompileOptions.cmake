# rsms_project_options: the warnings and sanitizers every target of ours links against.
# Generated code (fastddsgen output) does not link this, so it is exempt from -Werror.
add_library(rsms_project_options INTERFACE)
target_compile_options(rsms_project_options INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(RSMS_SANITIZE)
  target_compile_options(rsms_project_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::function, std::regex) when
    # the sanitizers instrument it; they stay warnings in this build only.
    -Wno-error=maybe-uninitialized)
  target_link_options(rsms_project_options INTERFACE -fsanitize=address,undefined)
endif()

# Structural coverage (certification/docs/README.md, "Structural coverage"): the airborne libraries (components/,
# platform/, health/) are instrumented for gcov at -O0, so that every statement and branch of the source maps
# onto the object code; NDEBUG stays as in the delivered build (RelWithDebInfo), so the measured branches are the
# delivered ones. Ground code and the tests keep the build's optimisation (at -O0 the renderer made the image
# tests run past their time-outs); they link the gcov runtime only. Generated code (idl/) is not instrumented.
# Used by the `certification` target in its own build folder.
option(RSMS_COVERAGE "Instrument airborne code for gcov/gcovr structural coverage (--coverage -O0)" OFF)
if(RSMS_COVERAGE)
  target_link_options(rsms_project_options INTERFACE --coverage)
endif()

# MC/DC (certification/docs/README.md, "Structural coverage", MC/DC): clang 19's source-based coverage with MC/DC
# (-fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc) on the same airborne libraries at -O0, NDEBUG kept;
# everything else only links the profile runtime. Needs clang >= 19 (-DCMAKE_CXX_COMPILER=clang++-19); used by the
# `certification` target in its own build folder (build/mcdc). Not together with RSMS_COVERAGE (gcov's).
option(RSMS_MCDC "Instrument airborne code for clang MC/DC coverage (-fcoverage-mcdc -O0; clang >= 19)" OFF)
if(RSMS_MCDC)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 19)
    message(FATAL_ERROR "RSMS_MCDC needs clang >= 19 (found ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}): "
                        "configure with -DCMAKE_C_COMPILER=clang-19 -DCMAKE_CXX_COMPILER=clang++-19")
  endif()
  if(RSMS_COVERAGE)
    message(FATAL_ERROR "RSMS_MCDC and RSMS_COVERAGE instrument the same code two ways: use two build folders")
  endif()
  target_link_options(rsms_project_options INTERFACE -fprofile-instr-generate)
endif()

# clang-tidy on project code only: generated code (idl/) sets CXX_CLANG_TIDY off for itself.
if(RSMS_CLANG_TIDY)
  find_program(CLANG_TIDY_PROGRAM clang-tidy REQUIRED)
  set(CMAKE_CXX_CLANG_TIDY ${CLANG_TIDY_PROGRAM} --quiet)
endif()

# rsms_add_library(name SOURCES ... DEPS ...): a project library with the project's options.
function(rsms_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE rsms_project_options)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  if(RSMS_COVERAGE AND folder MATCHES "^(components|platform|health)(/|$)")
    target_compile_options(${name} PRIVATE --coverage -O0 -fprofile-abs-path)
  endif()
  if(RSMS_MCDC AND folder MATCHES "^(components|platform|health)(/|$)")
    target_compile_options(${name} PRIVATE -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc -O0)
  endif()
endfunction()
