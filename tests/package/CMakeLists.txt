# The install tree, the package config and the .deb, checked by using them (the scripts say
# what each checks). Both run the whole install, so they need every binary built.
if(NOT TARGET somaplan-daemon OR NOT TARGET somaplan-client OR NOT TARGET adept-sim)
  return()  # SOMAPLAN_BUILD_SERVER=OFF: no daemon to install
endif()
add_test(NAME package_install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install)
set_tests_properties(package_install PROPERTIES TIMEOUT 300 LABELS "package;slow")
find_program(SOMAPLAN_DPKG_DEB dpkg-deb)
if(SOMAPLAN_DPKG_DEB)
  add_test(NAME package_deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/deb)
  set_tests_properties(package_deb PROPERTIES TIMEOUT 300 LABELS "package;slow")
endif()
