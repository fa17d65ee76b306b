# `cpack -G DEB` in the build folder: taskrec_<version>_<arch>.deb, Depends from dpkg-shlibdeps, the
# service unit, and the configuration under /etc/taskrec as conffiles (an owner's edits survive upgrades).
# One package holds every install component, the /etc copy (component etc) included; a plain
# `cmake --install` leaves /etc alone.
install(DIRECTORY ${TASKREC_ROOT}/config/ DESTINATION /etc/taskrec COMPONENT etc EXCLUDE_FROM_ALL
  PATTERN "systemd" EXCLUDE)
file(GLOB_RECURSE TASKREC_CONFIG_FILES RELATIVE ${TASKREC_ROOT}/config ${TASKREC_ROOT}/config/*.yaml)
set(TASKREC_CONFFILES "")
foreach(f ${TASKREC_CONFIG_FILES})
  string(APPEND TASKREC_CONFFILES "/etc/taskrec/${f}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/debian/conffiles "${TASKREC_CONFFILES}")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME taskrec)
set(CPACK_PACKAGE_VENDOR "taskrec")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "task recognition and prediction for a robot watching a kitchen")
set(CPACK_PACKAGE_CONTACT "taskrec developers <taskrec@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_COMPONENTS_ALL runtime dev etc)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/debian/conffiles)
include(CPack)
