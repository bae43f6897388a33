# The install as a user meets it: a relocated install runs, and a project builds against the
# installed CMake package. Each installs the build to its own temporary prefix.
add_test(NAME "install/relocated_run: a moved install runs a ladder with the source unreachable"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/relocated_run.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
add_test(NAME "install/consumer_builds: a project builds and runs against find_package(skiskill)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_build.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(
  "install/relocated_run: a moved install runs a ladder with the source unreachable"
  "install/consumer_builds: a project builds and runs against find_package(skiskill)"
  PROPERTIES TIMEOUT 300)
