# The Python modules of gendyn_add_python_module, tested with pytest against known physics
# (test_kernels.py): report_rrr (the test suite's model library: symbolic parameters, every
# kernel) and the consumer test's URDF arm (generated here from the file: no parameters).
# Skipped, with a status message, without pybind11 or without pytest and NumPy for the interpreter.
gendyn_find_python(gendyn_python_found)
if(gendyn_python_found)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(STATUS "gendyn: ${Python3_EXECUTABLE} has no numpy or pytest (Debian: python3-numpy python3-pytest); the test 'python' is skipped")
    set(gendyn_python_found FALSE)
  endif()
else()
  message(STATUS "gendyn: the test 'python' is skipped")
endif()
if(gendyn_python_found)
  set(modules ${CMAKE_CURRENT_BINARY_DIR}/modules)
  gendyn_add_python_module(python_report_rrr gendyn_model_report_rrr)
  gendyn_add_python_module(python_consumer_arm ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/consumer_arm.urdf)
  set_target_properties(python_report_rrr python_consumer_arm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${modules})
  add_test(NAME python_kernels
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_kernels.py)
  set_tests_properties(python_kernels PROPERTIES LABELS python TIMEOUT 120 ENVIRONMENT "PYTHONPATH=${modules}")
endif()
