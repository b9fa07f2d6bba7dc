# The wire types. fastddsgen 2.3 runs at build time on every idl/*.idl; its output lands in the build tree
# (build/generated/rsms_idl/) and is never committed. Users include "rsms_idl/BladeState.h" and so on.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(RSMS_IDL_FILES BladeState StereoCentroids RotorHarmonics HealthStatus SessionConfiguration RotorState)
# The IDL files each one includes (its generation depends on them too).
set(RSMS_IDL_INCLUDES_RotorState BladeState)
set(generated_root ${CMAKE_BINARY_DIR}/generated)
set(generated_dir ${generated_root}/rsms_idl)
set(generated_sources)
foreach(type ${RSMS_IDL_FILES})
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${type}.idl)
  set(included)
  set(script ${PROJECT_SOURCE_DIR}/cmake/RunFastddsgen.cmake)
  foreach(other ${RSMS_IDL_INCLUDES_${type}})
    list(APPEND included ${CMAKE_CURRENT_SOURCE_DIR}/${other}.idl)
    set(script ${PROJECT_SOURCE_DIR}/cmake/RunFastddsgenIncluding.cmake)
  endforeach()
  set(outputs ${generated_dir}/${type}.h ${generated_dir}/${type}.cxx
              ${generated_dir}/${type}PubSubTypes.h ${generated_dir}/${type}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN} -DIDL=${idl} -DOUT_DIR=${generated_dir}
            -DTYPE=${type} -P ${script}
    DEPENDS ${idl} ${included} ${script} ${PROJECT_SOURCE_DIR}/cmake/RunFastddsgen.cmake
    COMMENT "fastddsgen ${type}.idl"
    VERBATIM)
  list(APPEND generated_sources ${outputs})
endforeach()

# Generated code: no project warnings (it is not ours); consumers see its headers as system headers.
add_library(rsms_idl STATIC ${generated_sources})
target_include_directories(rsms_idl SYSTEM PUBLIC ${generated_root} ${generated_dir})
target_link_libraries(rsms_idl PUBLIC fastcdr fastrtps)
target_compile_options(rsms_idl PRIVATE -w)
set_target_properties(rsms_idl PROPERTIES CXX_CLANG_TIDY "")
