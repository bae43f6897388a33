cmake_minimum_required(VERSION 3.25)
project(skiskill LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SKISKILL_BUILD_TESTS "Build the Catch2 tests" ON)
option(SKISKILL_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(SKISKILL_WERROR "Treat warnings as errors (CI turns this on)" OFF)
set(SKISKILL_SANITIZE "" CACHE STRING
    "Sanitizers for every project target, a comma list of address, undefined, leak, thread (empty: none)")
option(SKISKILL_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang: CC=clang CXX=clang++)" OFF)
# The Python module (pybind11-dev, installed by tools/install_deps.sh). Off by default in sanitizer
# and fuzz builds, whose instrumented module Python could not load.
if(SKISKILL_SANITIZE OR SKISKILL_FUZZ)
  set(skiskill_python_default OFF)
else()
  set(skiskill_python_default ON)
endif()
option(SKISKILL_BUILD_PYTHON "Build the Python module skiskill (needs pybind11-dev)"
       ${skiskill_python_default})
set(SKISKILL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python module installs, relative to the prefix (Debian's /usr layout)")

# A GNU build ID in every binary, a digest of its linked content: a sweep keys its cells on it
# (SkiskillBuildId), so that a changed program recomputes them. Debian's gcc and clang pass it
# already; named here so that no toolchain leaves it out.
add_link_options(-Wl,--build-id=sha1)

set(SKISKILL_WARNINGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false positives inside std::string concatenation (GCC PR 105329).
  list(APPEND SKISKILL_WARNINGS -Wno-restrict)
endif()
if(SKISKILL_WERROR)
  list(APPEND SKISKILL_WARNINGS -Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video videoio)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET)
if(SKISKILL_BUILD_PYTHON)
  # Debian's interpreter, the one with python3-numpy and python3-pytest (not another python3 on
  # PATH).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
endif()
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_library(EGL_LIBRARY NAMES EGL REQUIRED)
if(SKISKILL_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_library(skiskill_catch_main STATIC tests/catch_main.cc)
  target_link_libraries(skiskill_catch_main PUBLIC Catch2::Catch2)
endif()

include(cmake/skiskill_helpers.cmake)
# How a binary in this build tree finds the data (body model, scenarios, plot scripts) at run time,
# with no path compiled in: common/data_dir.h reads this file from a folder above the binary.
file(WRITE ${PROJECT_BINARY_DIR}/skiskill-data-dir.txt "${PROJECT_SOURCE_DIR}\n")
# Before any target: the flags apply to the compile and link of every target below.
skiskill_enable_sanitizers("${SKISKILL_SANITIZE}" ${SKISKILL_FUZZ})

add_subdirectory(common)
add_subdirectory(body)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(evaluator)
add_subdirectory(tracker)
add_subdirectory(pipeline)
add_subdirectory(tools)
if(SKISKILL_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/skiskill_install.cmake)
include(cmake/skiskill_cpack.cmake)
if(SKISKILL_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(tests/install)
endif()
if(SKISKILL_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(SKISKILL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
