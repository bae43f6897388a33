# Helpers that keep each folder's CMakeLists.txt to a few lines.
#
#   skiskill_add_library(NAME <target> SRCS <files> [DEPS <targets>])
#     skiskill_<module> is also skiskill::<module>, the name it has in the installed package.
#   skiskill_add_test(NAME <module/what> SRCS <files> [DEPS <targets>])
#
# Every test is a Catch2 executable registered with CTest one case at a time (catch_discover_tests),
# so `ctest -R body/` runs one module's cases.

function(skiskill_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_library(${ARG_NAME} STATIC ${ARG_SRCS})
  string(REGEX REPLACE "^skiskill_" "" export_name ${ARG_NAME})
  add_library(skiskill::${export_name} ALIAS ${ARG_NAME})
  set_target_properties(${ARG_NAME} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${ARG_NAME} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/skiskill>)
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

# skiskill_enable_sanitizers(<comma list> <fuzz ON/OFF>)
#
# -DSKISKILL_SANITIZE=address,undefined (or thread, or leak) adds -fsanitize=<list> to the compile
# and link of every target defined after the call (add_compile_options / add_link_options), with
# -fsanitize=float-cast-overflow beside `undefined` (GCC's `undefined` leaves it out),
# -fno-sanitize-recover=all (a report aborts: CI fails on any) and -fno-omit-frame-pointer (whole
# stacks). SKISKILL_FUZZ adds -fsanitize=fuzzer-no-link (clang's coverage for libFuzzer) to every
# target; the fuzz targets themselves link with -fsanitize=fuzzer.
function(skiskill_enable_sanitizers list fuzz)
  string(REPLACE "," ";" sanitizers "${list}")
  list(TRANSFORM sanitizers STRIP)
  list(REMOVE_ITEM sanitizers "")
  set(known address undefined leak thread)
  foreach(sanitizer ${sanitizers})
    if(NOT sanitizer IN_LIST known)
      message(FATAL_ERROR "SKISKILL_SANITIZE: unknown sanitizer '${sanitizer}' (allowed: ${known})")
    endif()
  endforeach()
  if("thread" IN_LIST sanitizers AND ("address" IN_LIST sanitizers OR "leak" IN_LIST sanitizers))
    message(FATAL_ERROR "SKISKILL_SANITIZE: thread cannot be combined with address or leak")
  endif()
  if(fuzz)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "SKISKILL_FUZZ needs clang (libFuzzer): configure a separate folder with "
                          "CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSKISKILL_FUZZ=ON")
    endif()
  endif()
  set(flags "")
  if(sanitizers)
    list(JOIN sanitizers "," joined)
    list(APPEND flags -fsanitize=${joined})
    if("undefined" IN_LIST sanitizers)
      list(APPEND flags -fsanitize=float-cast-overflow)
    endif()
    list(APPEND flags -fno-sanitize-recover=all -fno-omit-frame-pointer)
    message(STATUS "skiskill: sanitizers ${joined}")
  endif()
  if(fuzz)
    list(APPEND flags -fsanitize=fuzzer-no-link)
    if(NOT sanitizers)
      list(APPEND flags -fno-omit-frame-pointer)
    endif()
  endif()
  if(flags)
    add_compile_options(${flags})
    add_link_options(${flags})
  endif()
  set(SKISKILL_SANITIZERS "${sanitizers}" PARENT_SCOPE)
endfunction()
