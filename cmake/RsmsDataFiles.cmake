# rsms_data_file(SOURCE RELATIVE [PROGRAM]): a data file RSMS reads at run time (QoS profiles, default
# configurations, fault plans), declared once beside its source. It is installed as <prefix>/share/rsms/RELATIVE
# and staged at configure time as build/share/rsms/RELATIVE, so that build/bin/rsms and an installed bin/rsms
# find it by the same rule, relative to the executable (platform/runtime/data_paths.hpp); no target bakes in a
# source path. PROGRAM: installed executable (a script run by the user).
# The destination is literal ("share/rsms", not CMAKE_INSTALL_DATADIR): data_paths.hpp looks there.
function(rsms_data_file source relative)
  cmake_parse_arguments(ARG "PROGRAM" "" "" ${ARGN})
  get_filename_component(absolute ${source} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  get_filename_component(folder ${relative} DIRECTORY)
  get_filename_component(name ${relative} NAME)
  # COPYONLY: a copy (not a link into the source tree), refreshed whenever the source changes (CMake re-runs).
  configure_file(${absolute} ${PROJECT_BINARY_DIR}/share/rsms/${relative} COPYONLY)
  if(ARG_PROGRAM)
    install(PROGRAMS ${absolute} DESTINATION share/rsms/${folder} RENAME ${name})
  else()
    install(FILES ${absolute} DESTINATION share/rsms/${folder} RENAME ${name})
  endif()
  set_property(GLOBAL APPEND PROPERTY RSMS_DATA_FILES ${relative})
endfunction()
