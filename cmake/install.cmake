# Installation: `cmake --install build --prefix P` puts
#   P/bin/                       the executables,
#   P/share/taskrec/             the default configuration, models and scenarios (config/),
#   P/lib/, P/include/taskrec/   the reusable libraries and their headers,
#   P/lib/cmake/taskrec/         a CMake package: find_package(taskrec) gives taskrec::dbn, taskrec::model_io,
#                                taskrec::actions and taskrec::objects,
#   P/lib/systemd/system/        taskrec.service (docs/deploy.md).
# `cpack -G DEB` makes taskrec_<version>_<arch>.deb from the same rules, with the configuration also under
# /etc/taskrec as conffiles.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The libraries another robot project can link: the task DBN alone (model, learning, filtering, prediction,
# correction), its model-file reader, the gesture recognition and the object perception. None depends on the
# loop or the tools; the model-file reader reads files through hal/common's bounded, regular-file reads.
set(TASKREC_EXPORTED_LIBRARIES taskrec_algo taskrec_io taskrec_actions taskrec_objects taskrec_hal_common)
set_target_properties(taskrec_algo PROPERTIES EXPORT_NAME dbn)
set_target_properties(taskrec_io PROPERTIES EXPORT_NAME model_io)
set_target_properties(taskrec_actions PROPERTIES EXPORT_NAME actions)
set_target_properties(taskrec_objects PROPERTIES EXPORT_NAME objects)
set_target_properties(taskrec_hal_common PROPERTIES EXPORT_NAME hal_common)
foreach(lib ${TASKREC_EXPORTED_LIBRARIES})
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
install(TARGETS ${TASKREC_EXPORTED_LIBRARIES} EXPORT taskrec_targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/taskrec)
# Headers keep their place under the source root, so `#include "algo/dbn/filter.hpp"` works installed too.
install(DIRECTORY ${TASKREC_ROOT}/algo/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/taskrec/algo COMPONENT dev
  FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${TASKREC_ROOT}/hal/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/taskrec/hal COMPONENT dev
  FILES_MATCHING PATTERN "*.hpp" PATTERN "fake" EXCLUDE PATTERN "freenect" EXCLUDE PATTERN "replay" EXCLUDE)
install(FILES ${TASKREC_ROOT}/firmware_like/io/model_config.hpp ${TASKREC_ROOT}/firmware_like/io/yaml_lite.hpp
  ${TASKREC_ROOT}/firmware_like/io/yaml_fields.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/taskrec/firmware_like/io COMPONENT dev)
install(EXPORT taskrec_targets NAMESPACE taskrec:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taskrec
  COMPONENT dev)
configure_package_config_file(${TASKREC_ROOT}/cmake/taskrecConfig.cmake.in
  ${CMAKE_BINARY_DIR}/taskrecConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taskrec)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/taskrecConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/taskrecConfig.cmake ${CMAKE_BINARY_DIR}/taskrecConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taskrec COMPONENT dev)

# The programs a user runs.
set(TASKREC_INSTALLED_PROGRAMS taskrec taskrec-view taskrec-dbn taskrec-plot taskrec-record taskrec-listen taskrec-perceive
  taskrec-train-objects taskrec-train-gestures taskrec-depth-skeleton taskrec-sim-snapshot taskrec-bench)
foreach(program ${TASKREC_INSTALLED_PROGRAMS})
  if(NOT TARGET ${program})
    list(REMOVE_ITEM TASKREC_INSTALLED_PROGRAMS ${program})  # not built without OpenCV
  endif()
endforeach()
install(TARGETS ${TASKREC_INSTALLED_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The shipped configuration and models: P/share/taskrec is the last place the runtime looks for
# runtime.yaml (docs/deploy.md), and the package copies it to /etc/taskrec for the owner to edit.
install(DIRECTORY ${TASKREC_ROOT}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/taskrec COMPONENT runtime
  PATTERN "systemd" EXCLUDE)
install(FILES ${TASKREC_ROOT}/config/systemd/taskrec.service DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES ${TASKREC_ROOT}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY ${TASKREC_ROOT}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime
  FILES_MATCHING PATTERN "*.md")
