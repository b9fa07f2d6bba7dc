# cmake -DFASTDDSGEN=... -DIDL=... -DOUT_DIR=... -DTYPE=... -P RunFastddsgen.cmake
# Runs fastddsgen quietly; on failure prints its output and fails, and checks the files really appeared
# (fastddsgen 2.3 can exit 0 after a parse error).
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(COMMAND ${FASTDDSGEN} -replace -cs -d ${OUT_DIR} ${IDL}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
foreach(f ${TYPE}.h ${TYPE}.cxx ${TYPE}PubSubTypes.h ${TYPE}PubSubTypes.cxx)
  if(NOT EXISTS ${OUT_DIR}/${f})
    set(rc "missing ${f}")
  endif()
endforeach()
if(NOT rc EQUAL 0 OR out MATCHES "error")
  message(FATAL_ERROR "fastddsgen failed on ${IDL} (${rc}):\n${out}")
endif()
