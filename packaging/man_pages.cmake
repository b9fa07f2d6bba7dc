# Writes the man pages of rsms from its --help (help2man), one for `rsms` and one per command (rsms-CMD.1), and
# rsms-flight.1 from the flight executable's --help, into OUT, then the stamp STAMP. Run at build time (cmake -P) by packaging/CMakeLists.txt:
#   cmake -DRSMS=build/bin/rsms -DFLIGHT=build/bin/rsms-flight -DVERSION=0.1.0 -DHELP2MAN=/usr/bin/help2man
#         -DOUT=build/man/man1 -DSTAMP=... -P man_pages.cmake
# The commands are read from `rsms --help` (the lines under "Commands:"), so a new command gets its page without
# a change here. The help prints defaults found beside the executable (build/share/rsms/...): the install step
# puts the prefix in their place (install_man_pages.cmake).
foreach(var RSMS HELP2MAN OUT STAMP)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "man_pages.cmake: -D${var}= is missing")
  endif()
endforeach()

execute_process(COMMAND ${RSMS} --help OUTPUT_VARIABLE top RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${RSMS} --help exited with ${rc}")
endif()
string(REGEX REPLACE ".*\nCommands:\n" "" listing "${top}")
string(REGEX REPLACE "\n\n.*" "" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(common --no-info --no-discard-stderr --section 1 --source RSMS --version-option=--version)
execute_process(COMMAND ${HELP2MAN} ${common} --name "rotor state measurement system: blade lag, flap and pitch in flight"
                        --output ${OUT}/rsms.1 ${RSMS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed on ${RSMS} --help (${rc})")
endif()
set(count 1)
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^  ([a-z][a-z-]*) +(.*)$")
    continue()
  endif()
  set(cmd ${CMAKE_MATCH_1})
  set(summary "${CMAKE_MATCH_2}")
  if(cmd STREQUAL "help")
    continue()  # `rsms help` is `rsms --help`: rsms.1
  endif()
  execute_process(COMMAND ${HELP2MAN} ${common} "--help-option=${cmd} --help" --name "${summary}"
                          --output ${OUT}/rsms-${cmd}.1 ${RSMS} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "help2man failed on ${RSMS} ${cmd} --help (${rc})")
  endif()
  # help2man names the page after the program (rsms); this page is rsms-CMD (man rsms-CMD).
  file(READ ${OUT}/rsms-${cmd}.1 page)
  string(TOUPPER "rsms-${cmd}" title)
  string(REPLACE "\n.TH RSMS " "\n.TH ${title} " page "${page}")
  string(REPLACE "\n.SH NAME\nrsms \\- " "\n.SH NAME\nrsms-${cmd} \\- " page "${page}")
  file(WRITE ${OUT}/rsms-${cmd}.1 "${page}")
  math(EXPR count "${count} + 1")
endforeach()
# The flight executable (FLIGHT, optional): its page from its --help; it has no --version, the project's is given.
if(DEFINED FLIGHT)
  execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1 --source RSMS
                          --version-string=${VERSION} --name "the RSMS flight executable: the airborne components only"
                          --output ${OUT}/rsms-flight.1 ${FLIGHT} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "help2man failed on ${FLIGHT} --help (${rc})")
  endif()
  math(EXPR count "${count} + 1")
endif()
file(WRITE ${STAMP} "${count} man pages\n")
