# Helpers that keep each folder's CMakeLists.txt to a few lines.
#
#   skiskill_add_library(NAME <target> SRCS <files> [DEPS <targets>])
#   skiskill_add_test(NAME <module/what> SRCS <files> [DEPS <targets>])
#
# Every test is a Catch2 executable registered with CTest one case at a time (catch_discover_tests),
# so `ctest -R body/` runs one module's cases.

function(skiskill_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPS})
  target_compile_options(${ARG_NAME} PRIVATE ${SKISKILL_WARNINGS})
endfunction()

function(skiskill_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  if(NOT SKISKILL_BUILD_TESTS)
    return()
  endif()
  string(REPLACE "/" "_" target "test_${ARG_NAME}")
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE skiskill_catch_main ${ARG_DEPS})
  target_compile_options(${target} PRIVATE ${SKISKILL_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    SKISKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SKISKILL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${target} TEST_PREFIX "${ARG_NAME}: " WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       PROPERTIES TIMEOUT 900)
endfunction()
