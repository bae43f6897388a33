# The Python module `skiskill` (docs/python.md): python/skiskill/__init__.py beside the C++ half,
# _skiskill, built into ${PROJECT_BINARY_DIR}/python/skiskill/ (PYTHONPATH=build/python imports
# it from the build tree) and installed into SKISKILL_PYTHON_INSTALL_DIR.
# No link-time optimisation (pybind11 turns it on unless this is defined): the module is a thin
# binding over the static libraries, which are not LTO objects, and its LTO link ran serially
# (4 LTRANS jobs) in every build.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(skiskill_python MODULE skiskill_module.cc)
set_target_properties(skiskill_python PROPERTIES
  OUTPUT_NAME _skiskill
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/skiskill)
target_link_libraries(skiskill_python PRIVATE skiskill_pipeline)
target_compile_options(skiskill_python PRIVATE ${SKISKILL_WARNINGS})
add_custom_command(TARGET skiskill_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/skiskill/__init__.py
          ${PROJECT_BINARY_DIR}/python/skiskill/__init__.py)

install(TARGETS skiskill_python LIBRARY DESTINATION ${SKISKILL_PYTHON_INSTALL_DIR}/skiskill
        COMPONENT runtime)
install(FILES skiskill/__init__.py DESTINATION ${SKISKILL_PYTHON_INSTALL_DIR}/skiskill
        COMPONENT runtime)

if(SKISKILL_BUILD_TESTS)
  # The pytest suite, against the build tree's module and program.
  add_test(NAME "python/pytest: the bindings' suite (python/tests)"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties("python/pytest: the bindings' suite (python/tests)" PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SKISKILL_EXE=$<TARGET_FILE:skiskill>;SKISKILL_SOURCE=${PROJECT_SOURCE_DIR}")
endif()
