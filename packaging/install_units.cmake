# Install step of the systemd units (install(CODE), CMAKE_INSTALL_PREFIX and DESTDIR as the install gives them):
# each packaging/systemd/*.service.in with @RSMS_BINDIR@ = <prefix>/bin, and rsms.target, into
# <prefix>/lib/systemd/system (with prefix /usr: /usr/lib/systemd/system, where Debian 12's systemd looks).
# RSMS_UNIT_SOURCES is set by packaging/CMakeLists.txt in front of this file.
set(RSMS_BINDIR "${CMAKE_INSTALL_PREFIX}/bin")
set(destination "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib/systemd/system")
foreach(source IN LISTS RSMS_UNIT_SOURCES)
  get_filename_component(name ${source} NAME)
  string(REGEX REPLACE "\\.in$" "" name "${name}")
  configure_file(${source} ${destination}/${name} @ONLY)
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES ${destination}/${name})
  message(STATUS "Installing: ${destination}/${name}")
endforeach()
