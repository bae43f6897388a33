# OpenCV's codecs and video reader stay off skiskill's start (body/image_io.h): the program does not
# link libopencv_imgcodecs or libopencv_videoio (they and theirs, about 210 shared libraries, took
# about 0.3 s of every process's start), and no library of skiskill (tests aside) calls cv::imread,
# cv::imwrite, cv::imencode, cv::imdecode, cv::VideoCapture or cv::VideoWriter but body/image_io.cc.
# Fails naming the library it links or each file and call.
# Usage: cmake -DSOURCE=<source dir> -DPROGRAM=<skiskill> -P tests/lazy_opencv_io.cmake
cmake_policy(VERSION 3.25)
if(NOT SOURCE OR NOT PROGRAM)
  message(FATAL_ERROR "lazy_opencv_io.cmake: -DSOURCE=<source dir> -DPROGRAM=<skiskill> required")
endif()

find_program(READELF readelf REQUIRED)
execute_process(COMMAND ${READELF} -d ${PROGRAM} OUTPUT_VARIABLE dynamic RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "readelf -d ${PROGRAM} failed (${status})")
endif()
string(REGEX MATCHALL "NEEDED[^\n]*\\[[^]]*\\]" needed "${dynamic}")
if(NOT needed)
  message(FATAL_ERROR "readelf -d ${PROGRAM} lists no NEEDED library: not the program?")
endif()
set(broken "")
foreach(entry ${needed})
  if(entry MATCHES "libopencv_(imgcodecs|videoio)")
    string(APPEND broken "\n  ${PROGRAM} links ${CMAKE_MATCH_0} (${entry})")
  endif()
endforeach()

set(calls "cv::(imread|imwrite|imencode|imdecode|VideoCapture|VideoWriter)[^A-Za-z_]")
foreach(folder common body render scenarios tracker evaluator pipeline tools python)
  file(GLOB sources RELATIVE ${SOURCE} ${SOURCE}/${folder}/*.cc ${SOURCE}/${folder}/*.h)
  list(FILTER sources EXCLUDE REGEX "_test\\.(cc|h)$|^body/image_io\\.(cc|h)$")
  foreach(file ${sources})
    file(STRINGS ${SOURCE}/${file} lines REGEX "${calls}")
    foreach(line ${lines})
      if(NOT line MATCHES "^[ ]*//")
        string(STRIP "${line}" line)
        string(APPEND broken "\n  ${file}: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(broken)
  message(FATAL_ERROR "OpenCV's codecs or video reader used outside body/image_io.h:${broken}")
endif()
message(STATUS "${PROGRAM} links neither libopencv_imgcodecs nor libopencv_videoio; "
               "no library calls them but through body/image_io.h")
