# The layers of README's diagram, read from the sources: every #include "<folder>/..." of a
# library's own files (tests aside) names its own folder or one below it, the YAML-free half of
# common and the evaluator include neither YAML nor common_io, and the pipeline knows no command
# line. Fails naming each file and include that breaks a rule.
# Usage: cmake -DSOURCE=<source dir> -P tests/layers.cmake
cmake_policy(VERSION 3.25)
if(NOT SOURCE)
  message(FATAL_ERROR "layers.cmake: -DSOURCE=<source dir> is required")
endif()

# What each folder may include besides itself (folders below it).
set(below_common "")
set(below_body common)
set(below_render common body)
set(below_scenarios common body render)
set(below_tracker common body render)
set(below_evaluator common)
set(below_pipeline common body render scenarios tracker evaluator)
set(below_tools common body render scenarios tracker evaluator pipeline)
set(folders common body render scenarios tracker evaluator pipeline tools)
# common_io's headers and YAML: not for skiskill_common nor skiskill_evaluator.
set(io_includes "common/data_dir\\.h|common/interrupt\\.h|common/output_folder\\.h|common/yaml_reader\\.h|yaml-cpp/")
set(io_files common/data_dir common/interrupt common/output_folder common/yaml_reader
             evaluator/weights_file)

set(broken "")
foreach(folder ${folders})
  file(GLOB sources RELATIVE ${SOURCE} ${SOURCE}/${folder}/*.cc ${SOURCE}/${folder}/*.h)
  list(FILTER sources EXCLUDE REGEX "_test\\.(cc|h)$")
  if(NOT sources)
    list(APPEND broken "${folder}/ has no sources: the rules read nothing")
  endif()
  foreach(source ${sources})
    file(STRINGS ${SOURCE}/${source} includes REGEX "^#include [\"<]")
    string(REGEX REPLACE "\\.(cc|h)$" "" stem ${source})
    foreach(line ${includes})
      string(REGEX REPLACE "^#include [\"<]([^\">]*)[\">].*$" "\\1" included "${line}")
      if(line MATCHES "^#include \"([a-z_]+)/")
        set(target_folder ${CMAKE_MATCH_1})
        if(NOT target_folder STREQUAL folder AND NOT target_folder IN_LIST below_${folder})
          list(APPEND broken "${source} includes ${included}: ${folder}/ may include only ${folder}/ and [${below_${folder}}]")
        endif()
      endif()
      if((folder STREQUAL "common" OR folder STREQUAL "evaluator") AND NOT stem IN_LIST io_files
         AND included MATCHES "^(${io_includes})")
        list(APPEND broken "${source} includes ${included}: skiskill_${folder} must need Eigen only (common_io and YAML are above it)")
      endif()
      if(NOT folder STREQUAL "tools" AND included MATCHES "^(CLI/|httplib\\.h)")
        list(APPEND broken "${source} includes ${included}: only tools/ knows the command line and the fit page's server")
      endif()
    endforeach()
  endforeach()
endforeach()

if(broken)
  list(JOIN broken "\n  " text)
  message(FATAL_ERROR "layers: includes against README's layers:\n  ${text}")
endif()
message(STATUS "layers: every library includes only its own layer and those below it")
