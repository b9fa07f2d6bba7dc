# cmake -DFASTDDSGEN=... -DIDL=... -DOUT_DIR=... -DTYPE=... -P RunFastddsgenIncluding.cmake
# RunFastddsgen.cmake for an IDL that includes another (RotorState.idl includes BladeState.idl): fastddsgen then
# also writes the included type's files, which that type's own command writes too, and two commands writing one
# file race in a parallel build. So it runs into a directory of its own and only TYPE's files are kept.
# (A script of its own, not an option of RunFastddsgen.cmake: every IDL command depends on that file, and a
# change to it would regenerate every type and rebuild everything that includes one.)
set(final_dir ${OUT_DIR})
set(OUT_DIR ${final_dir}/.${TYPE}.fastddsgen)
file(REMOVE_RECURSE ${OUT_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/RunFastddsgen.cmake)  # runs fastddsgen into OUT_DIR and checks TYPE's files
foreach(f ${TYPE}.h ${TYPE}.cxx ${TYPE}PubSubTypes.h ${TYPE}PubSubTypes.cxx)
  file(COPY_FILE ${OUT_DIR}/${f} ${final_dir}/${f})
endforeach()
file(REMOVE_RECURSE ${OUT_DIR})
