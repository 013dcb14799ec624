# Run by `cmake --install` and cpack (SomaplanInstall.cmake sets SOMAPLAN_SOURCE_DIR,
# SOMAPLAN_BINARY_DIR, SOMAPLAN_BINDIR, SOMAPLAN_DOCDIR first): writes the systemd unit and
# the daemon's config for the prefix being installed into, since the unit names absolute
# paths and --prefix may differ from the configured prefix. The config goes to /etc when the
# prefix is /usr (the .deb), else to <prefix>/etc; an existing config is left as it is.
# (cpack DEB installs with DESTDIR = its staging folder and the package's prefix; a generator
# that installs into staging + prefix instead is handled by SOMAPLAN_PACKAGE_PREFIX below.)
#
# Under cpack the install goes to a staging folder + the package's prefix; cpack_options.cmake
# names that prefix in SOMAPLAN_PACKAGE_PREFIX, so the unit gets the paths the package has.
if(DEFINED ENV{SOMAPLAN_PACKAGE_PREFIX})
  set(_prefix "$ENV{SOMAPLAN_PACKAGE_PREFIX}")
  string(LENGTH "${CMAKE_INSTALL_PREFIX}" _n)
  string(LENGTH "${_prefix}" _m)
  math(EXPR _n "${_n} - ${_m}")
  string(SUBSTRING "${CMAKE_INSTALL_PREFIX}" 0 ${_n} _root)  # the staging folder
else()
  set(_prefix "${CMAKE_INSTALL_PREFIX}")
  set(_root "")
endif()
if(_prefix STREQUAL "/usr")
  set(_etc /etc)
else()
  set(_etc "${_prefix}/etc")
endif()
set(SOMAPLAN_CONFIG_FILE "${_etc}/somaplan/somaplan.json")
set(SOMAPLAN_DAEMON "${_prefix}/${SOMAPLAN_BINDIR}/somaplan-daemon")
set(SOMAPLAN_README "${_prefix}/${SOMAPLAN_DOCDIR}/README.md")
configure_file("${SOMAPLAN_SOURCE_DIR}/packaging/somaplan.service.in"
               "${SOMAPLAN_BINARY_DIR}/packaging/somaplan.service" @ONLY)
file(INSTALL "${SOMAPLAN_BINARY_DIR}/packaging/somaplan.service"
     DESTINATION "${_root}${_prefix}/lib/systemd/system")
# file(INSTALL) puts DESTDIR in front by itself; EXISTS must be told.
if(NOT EXISTS "$ENV{DESTDIR}${_root}${SOMAPLAN_CONFIG_FILE}")
  file(INSTALL "${SOMAPLAN_SOURCE_DIR}/packaging/somaplan.json" DESTINATION "${_root}${_etc}/somaplan")
endif()
