# What `cmake --install` puts where (GNUInstallDirs), and the CPack .deb built from it:
#   bin/                          somaplan, somaplan-daemon, somaplan-client, adept-sim
#   share/somaplan/dashboard/     the built page (when this build made it; the daemon's default)
#   share/doc/somaplan/           README.md, docs/, the example config
#   lib/systemd/system/           somaplan.service (DynamicUser, state in /var/lib/somaplan)
#   etc/somaplan/somaplan.json    the daemon's config file (/etc when the prefix is /usr)
#   lib/libsomaplan_planner.a, include/somaplan/, lib/cmake/somaplan/   find_package(somaplan)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_somaplan_bins somaplan)
foreach(bin somaplan-daemon somaplan-client adept-sim)
  if(TARGET ${bin})
    list(APPEND _somaplan_bins ${bin})
  endif()
endforeach()
install(TARGETS ${_somaplan_bins} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The dashboard is whatever clients/dashboard built into the build tree; OPTIONAL because a
# build may turn the page off (SOMAPLAN_BUILD_DASHBOARD=OFF).
if(DEFINED SOMAPLAN_DASHBOARD_OUT)
  set(_somaplan_dashboard ${SOMAPLAN_DASHBOARD_OUT})
else()
  set(_somaplan_dashboard ${PROJECT_BINARY_DIR}/dashboard)
endif()
install(DIRECTORY ${_somaplan_dashboard}/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/somaplan/dashboard OPTIONAL)

install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# The daemon's config and its unit, written for the prefix installed into
# (cmake/install_service.cmake); the unit's stop timeout is above the daemon's drain grace
# (server/include/somaplan/server/config.h, 20 s) so that a stop lets running jobs finish
# (tests/package checks the two against each other).
set(SOMAPLAN_STOP_TIMEOUT 30)
install(CODE "set(SOMAPLAN_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
  set(SOMAPLAN_BINARY_DIR \"${PROJECT_BINARY_DIR}\")
  set(SOMAPLAN_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(SOMAPLAN_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  set(SOMAPLAN_STOP_TIMEOUT ${SOMAPLAN_STOP_TIMEOUT})")
install(SCRIPT cmake/install_service.cmake)
install(FILES packaging/somaplan.json DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# The planning library for other CMake projects: find_package(somaplan) then link
# somaplan::planner (the same name a parent project gets from add_subdirectory).
install(TARGETS somaplan_planner EXPORT somaplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY planner/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT somaplanTargets NAMESPACE somaplan::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/somaplan)
configure_package_config_file(cmake/somaplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/somaplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/somaplan)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/somaplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/somaplanConfig.cmake
              ${PROJECT_BINARY_DIR}/somaplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/somaplan)

# `cpack -G DEB` in the build directory (built with tools/install-deps.sh's build profile, which
# has libcli11-dev; CLI11 is header-only, so it adds nothing to Depends): a bookworm package installing under /usr (the unit
# in /usr/lib/systemd/system, the config as a conffile in /etc) whatever the configured prefix.
set(CPACK_PACKAGE_NAME somaplan)
set(CPACK_PACKAGE_VENDOR "somaplan")
set(CPACK_PACKAGE_CONTACT "somaplan maintainers <somaplan@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "planning daemon for robotic assembly of Soma-cube figures")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# Read by cpack before it installs: tells install_service.cmake the package's prefix.
file(WRITE ${PROJECT_BINARY_DIR}/packaging/cpack_options.cmake
     "set(ENV{SOMAPLAN_PACKAGE_PREFIX} \"\${CPACK_PACKAGING_INSTALL_PREFIX}\")\n")
set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/packaging/cpack_options.cmake)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends from the binaries' shared libraries
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/debian/conffiles ${PROJECT_SOURCE_DIR}/packaging/debian/postinst ${PROJECT_SOURCE_DIR}/packaging/debian/prerm
    ${PROJECT_SOURCE_DIR}/packaging/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_GENERATOR DEB)
include(CPack)
