# Install step of the man pages (install(SCRIPT), CMAKE_INSTALL_PREFIX and DESTDIR as the install gives them): copies
# build/man/man1/*.1 into <prefix>/share/man/man1, the build folder in the help's defaults replaced by the prefix
# (the help was run from build/bin, whose data files are build/share/rsms/...; installed, they are <prefix>/share/rsms).
# RSMS_MAN_DIR and RSMS_BUILD_DIR are set by packaging/CMakeLists.txt in front of this file.
file(GLOB pages ${RSMS_MAN_DIR}/*.1)
if(NOT pages)
  message(FATAL_ERROR "no man pages in ${RSMS_MAN_DIR}: build the project first (target rsms_man_pages)")
endif()
set(destination "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/share/man/man1")
file(MAKE_DIRECTORY ${destination})
foreach(page IN LISTS pages)
  get_filename_component(name ${page} NAME)
  file(READ ${page} text)
  # help2man writes a hyphen as roff's \- (build-asan/ becomes build\-asan/): both spellings are the build folder.
  string(REPLACE "-" "\\-" escaped_build_dir "${RSMS_BUILD_DIR}")
  string(REPLACE "${escaped_build_dir}" "${CMAKE_INSTALL_PREFIX}" text "${text}")
  string(REPLACE "${RSMS_BUILD_DIR}" "${CMAKE_INSTALL_PREFIX}" text "${text}")
  file(WRITE ${destination}/${name} "${text}")
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES ${destination}/${name})
  message(STATUS "Installing: ${destination}/${name}")
endforeach()
