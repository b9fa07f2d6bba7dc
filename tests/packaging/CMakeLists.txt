# rsms_packaging_tests: cmake --install into temporary prefixes, the installed tree run from a copy with the source
# and build trees hidden, the man pages, the Debian package (cpack) and the systemd units (packaging/).
rsms_add_test(rsms_packaging_tests SOURCES install_test.cpp DEPS)
add_dependencies(rsms_packaging_tests rsms rsms_man_pages)
find_program(RSMS_SYSTEMD_ANALYZE_PROGRAM systemd-analyze)  # absent: the units test is skipped (NOT RUN)
find_program(RSMS_UNSHARE_PROGRAM unshare REQUIRED)
find_program(RSMS_DPKG_DEB_PROGRAM dpkg-deb REQUIRED)
find_program(RSMS_ENV_PROGRAM env REQUIRED)
find_program(RSMS_SH_PROGRAM sh REQUIRED)
set(analyze "${RSMS_SYSTEMD_ANALYZE_PROGRAM}")
if(NOT RSMS_SYSTEMD_ANALYZE_PROGRAM)
  set(analyze "")
endif()
# An instrumented executable (sanitizers, gcov, clang's profile) holds the build's source and profile paths as data:
# the check that no installed file names them leaves the executable out there.
set(instrumented 0)
if(RSMS_SANITIZE OR RSMS_COVERAGE OR RSMS_MCDC)
  set(instrumented 1)
endif()
# Only this source names paths of the machine (an absolute path would miss ccache for every file of the test).
set_source_files_properties(install_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";RSMS_BUILD_DIR=\"${CMAKE_BINARY_DIR}\";RSMS_CMAKE=\"${CMAKE_COMMAND}\";RSMS_CPACK=\"${CMAKE_CPACK_COMMAND}\";RSMS_VERSION=\"${PROJECT_VERSION}\";RSMS_SYSTEMD_ANALYZE=\"${analyze}\";RSMS_UNSHARE=\"${RSMS_UNSHARE_PROGRAM}\";RSMS_DPKG_DEB=\"${RSMS_DPKG_DEB_PROGRAM}\";RSMS_ENV=\"${RSMS_ENV_PROGRAM}\";RSMS_SH=\"${RSMS_SH_PROGRAM}\";RSMS_INSTRUMENTED_BUILD=${instrumented}")
# The package on a clean Debian 12 root (debootstrap, cached in /var/cache/rsms/clean-root; skipped unless root).
rsms_add_test(rsms_clean_root_tests SOURCES clean_root_test.cpp DEPS)
add_dependencies(rsms_clean_root_tests rsms rsms_man_pages)
find_program(RSMS_DEBOOTSTRAP_PROGRAM debootstrap PATHS /usr/sbin /sbin)
set(debootstrap "${RSMS_DEBOOTSTRAP_PROGRAM}")
if(NOT RSMS_DEBOOTSTRAP_PROGRAM)
  set(debootstrap "/nonexistent/debootstrap")
endif()
set_source_files_properties(clean_root_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "RSMS_BUILD_DIR=\"${CMAKE_BINARY_DIR}\";RSMS_CPACK=\"${CMAKE_CPACK_COMMAND}\";RSMS_VERSION=\"${PROJECT_VERSION}\";RSMS_DEBOOTSTRAP=\"${debootstrap}\";RSMS_CLEAN_ROOT_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/clean_root.sh\";RSMS_INSTRUMENTED_BUILD=${instrumented}")
