# Install rules, the exported CMake package and the Debian package (docs/install.md).
#
#   <prefix>/bin/skiskill
#   <prefix>/share/skiskill/{body/model,scenarios,tools/plot_*.py}   data, found at run time from
#                                                                    the executable (data_dir.h)
#   <prefix>/include/skiskill/<module>/*.h                           public headers
#   <prefix>/lib/<multiarch>/libskiskill_<target>.a                  static libraries
#   <prefix>/lib/<multiarch>/cmake/skiskill/                         find_package(skiskill CONFIG)
# (<multiarch>: Debian's x86_64-linux-gnu on amd64, as the .deb puts them under /usr.)
#
# Three export sets, so that a project takes only the dependencies of what it uses:
#   skiskill-core-targets  common, evaluator                   Eigen (and nlohmann_json's headers)
#   skiskill-io-targets    common_io, evaluator_io             also yaml-cpp and libdl
#   skiskill-targets       body, render, scenarios, tracker,   also assimp, OpenCV, OSMesa, EGL
#                          pipeline
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# GNUInstallDirs picks Debian's multiarch folder only for the prefix /usr, but the .deb is made
# from a build configured for /usr/local (cpack puts it under /usr): so under every prefix, unless
# CMAKE_INSTALL_LIBDIR was set to something else than GNUInstallDirs' "lib", the libraries and
# the CMake package go where Debian's own do. find_package searches there.
if(CMAKE_LIBRARY_ARCHITECTURE AND CMAKE_INSTALL_LIBDIR STREQUAL "lib")
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()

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

# Headers by folder; libraries by export set.
foreach(module common evaluator body render scenarios tracker pipeline)
  file(GLOB headers ${PROJECT_SOURCE_DIR}/${module}/*.h)
  list(FILTER headers EXCLUDE REGEX "_test[^/]*\\.h$")
  install(FILES ${headers} DESTINATION ${SKISKILL_INSTALL_INCLUDEDIR}/${module} COMPONENT dev)
endforeach()

set(skiskill_export_sets core io full)
set(skiskill_core_targets skiskill_common skiskill_evaluator)
set(skiskill_io_targets skiskill_common_io skiskill_evaluator_io)
set(skiskill_full_targets skiskill_body skiskill_render skiskill_scenarios skiskill_tracker
                          skiskill_pipeline_files skiskill_pipeline)
set(skiskill_core_export skiskill-core-targets)
set(skiskill_io_export skiskill-io-targets)
set(skiskill_full_export skiskill-targets)
foreach(set ${skiskill_export_sets})
  install(TARGETS ${skiskill_${set}_targets} EXPORT ${skiskill_${set}_export}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(EXPORT ${skiskill_${set}_export} NAMESPACE skiskill:: DESTINATION ${SKISKILL_INSTALL_CMAKEDIR}
          COMPONENT dev)
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/skiskill-config.cmake.in
                              ${PROJECT_BINARY_DIR}/skiskill-config.cmake
                              INSTALL_DESTINATION ${SKISKILL_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/skiskill-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/skiskill-config.cmake
              ${PROJECT_BINARY_DIR}/skiskill-config-version.cmake
        DESTINATION ${SKISKILL_INSTALL_CMAKEDIR} COMPONENT dev)
