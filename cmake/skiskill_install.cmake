# Install rules, the exported CMake package and the Debian package (docs/install.md).
#
#   <prefix>/bin/skiskill
#   <prefix>/share/skiskill/{body/model,scenarios,tools/plot_*.py}   data, found at run time from
#                                                                    the executable (data_dir.h)
#   <prefix>/include/skiskill/<module>/*.h                           public headers
#   <prefix>/lib/libskiskill_<module>.a                              static libraries
#   <prefix>/lib/cmake/skiskill/                                     find_package(skiskill CONFIG)
#
# Two export sets: skiskill-core-targets (common, evaluator: Eigen, yaml-cpp, nlohmann_json) and
# skiskill-targets (body, render, scenarios, tracker: also assimp, OpenCV, OSMesa, EGL), so that a
# project using only the evaluator needs none of the GL or vision libraries.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SKISKILL_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/skiskill)
set(SKISKILL_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/skiskill)
set(SKISKILL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/skiskill)

install(TARGETS skiskill RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

install(DIRECTORY body/model DESTINATION ${SKISKILL_INSTALL_DATADIR}/body COMPONENT runtime)
install(DIRECTORY scenarios/ DESTINATION ${SKISKILL_INSTALL_DATADIR}/scenarios COMPONENT runtime
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.csv" PATTERN "README.md")
install(FILES tools/plot_report.py tools/plot_sweep.py
        DESTINATION ${SKISKILL_INSTALL_DATADIR}/tools COMPONENT runtime)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT runtime
        FILES_MATCHING PATTERN "*.md")

set(skiskill_core_modules common evaluator)
set(skiskill_full_modules body render scenarios tracker)
foreach(module ${skiskill_core_modules} ${skiskill_full_modules})
  file(GLOB headers ${PROJECT_SOURCE_DIR}/${module}/*.h)
  list(FILTER headers EXCLUDE REGEX "_test[^/]*\\.h$")
  install(FILES ${headers} DESTINATION ${SKISKILL_INSTALL_INCLUDEDIR}/${module} COMPONENT dev)
endforeach()

list(TRANSFORM skiskill_core_modules PREPEND skiskill_ OUTPUT_VARIABLE core_targets)
list(TRANSFORM skiskill_full_modules PREPEND skiskill_ OUTPUT_VARIABLE full_targets)
install(TARGETS ${core_targets} EXPORT skiskill-core-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS ${full_targets} EXPORT skiskill-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT skiskill-core-targets NAMESPACE skiskill:: DESTINATION ${SKISKILL_INSTALL_CMAKEDIR}
        COMPONENT dev)
install(EXPORT skiskill-targets NAMESPACE skiskill:: DESTINATION ${SKISKILL_INSTALL_CMAKEDIR}
        COMPONENT dev)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/skiskill-config.cmake.in
                              ${PROJECT_BINARY_DIR}/skiskill-config.cmake
                              INSTALL_DESTINATION ${SKISKILL_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/skiskill-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/skiskill-config.cmake
              ${PROJECT_BINARY_DIR}/skiskill-config-version.cmake
        DESTINATION ${SKISKILL_INSTALL_CMAKEDIR} COMPONENT dev)
