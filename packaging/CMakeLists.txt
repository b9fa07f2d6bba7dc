# packaging: what `cmake --install build --prefix P` and `cpack -G DEB` deliver besides the executables (each
# executable's install rule is beside it) and the data files (rsms_data_file, beside each file): the man pages, the
# documentation, the systemd units of the flight computer and the Debian package's settings (docs/install.md).

# Man pages from `--help` (help2man), rebuilt whenever rsms or rsms-flight is: build/man/man1/rsms.1, rsms-CMD.1 per
# command and rsms-flight.1.
find_program(RSMS_HELP2MAN help2man REQUIRED)  # scripts/setup.sh installs it
set(RSMS_MAN_DIR ${CMAKE_BINARY_DIR}/man/man1)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/man_pages.stamp
  # detect_leaks=0: in the sanitizer build a leak report at the exit of `rsms CMD --help` is not a man page's concern.
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
          ${CMAKE_COMMAND} -DRSMS=$<TARGET_FILE:rsms> -DFLIGHT=$<TARGET_FILE:rsms-flight> -DVERSION=${PROJECT_VERSION}
          -DHELP2MAN=${RSMS_HELP2MAN} -DOUT=${RSMS_MAN_DIR}
          -DSTAMP=${CMAKE_BINARY_DIR}/man/man_pages.stamp -P ${CMAKE_CURRENT_SOURCE_DIR}/man_pages.cmake
  DEPENDS rsms rsms-flight ${CMAKE_CURRENT_SOURCE_DIR}/man_pages.cmake
  COMMENT "Man pages of rsms from its --help (help2man)" VERBATIM)
add_custom_target(rsms_man_pages ALL DEPENDS ${CMAKE_BINARY_DIR}/man/man_pages.stamp)
install(CODE "set(RSMS_MAN_DIR \"${RSMS_MAN_DIR}\")
  set(RSMS_BUILD_DIR \"${CMAKE_BINARY_DIR}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_man_pages.cmake\")")

# systemd units, one per role of the flight computer, and rsms.target for them all; ExecStart names <prefix>/bin.
set(units rsms-acquisition.service.in rsms-estimation-primary.service.in rsms-estimation-backup.service.in
          rsms-health.service.in rsms.target)
list(TRANSFORM units PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/systemd/)
install(CODE "set(RSMS_UNIT_SOURCES \"${units}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_units.cmake\")")
rsms_data_file(systemd/rsms.default systemd/rsms.default)  # the example of /etc/default/rsms the units read

# Documentation: the README and every docs/ folder's pages, laid out as in the repository.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/rsms)
foreach(folder docs tools/docs health/docs simulation/docs platform/docs platform/config/docs platform/dds/docs
               platform/links/docs platform/runtime/docs components/acquisition/docs components/estimation/docs
               components/smart_camera/docs)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${folder})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION share/doc/rsms/${folder}
            FILES_MATCHING PATTERN "*.md" PATTERN "*.svg" PATTERN "*.png")
  endif()
endforeach()

# The Debian package: rsms_<version>_amd64.deb, its runtime dependencies from the executables' shared libraries
# (dpkg-shlibdeps), installed under /usr, stripped.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rsms)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}: blade lag, flap and pitch in flight from a stereo pair")
set(CPACK_PACKAGE_CONTACT "RSMS flight-test software team <rsms@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "The rsms command (ground tools and the airborne roles), its QoS profiles, \
configurations and fault plans (/usr/share/rsms), man pages, documentation and the systemd units of the flight \
computer (rsms.target).")
# Maintainer scripts: systemd reloads its units on install and removal (nothing is enabled or started).
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)  # the scripts 0755 in the package whatever the checkout's modes
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "openssl")  # share/rsms/dds/security/make_test_pki.sh makes a test PKI with it
include(CPack)
