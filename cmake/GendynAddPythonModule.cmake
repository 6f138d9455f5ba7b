# gendyn_add_python_module(<target> <model> [MODULE <name>] [<gendyn_add_model options>...])
#
# Builds a Python extension module (pybind11) of a model's kernels for NumPy users: every core
# kernel (transforms, mass_matrix, gravity, inverse_dynamics, dynamics) and each optional one the
# model was generated with, NumPy arrays in and out (a wrong shape raises ValueError), and, when
# the model has symbolic parameters, a class Params with one attribute per parameter (setting
# one recomputes the derived terms) that every kernel takes as its last argument `params`.
#
# <model> is a target of gendyn_add_model(), or a model file, for which the kernels are generated
# here (target <target>_kernels; the remaining options go to gendyn_add_model). MODULE is the
# name Python imports (default: the model's name); the module is written to the target's binary
# directory (LIBRARY_OUTPUT_DIRECTORY to change it).
#
# Needs Python 3 (interpreter and development files) and pybind11 (Debian: pybind11-dev,
# python3-dev, python3-numpy). Python3_EXECUTABLE defaults to /usr/bin/python3 where it exists:
# the system's interpreter, whose packages (python3-numpy) apt installs, rather than whichever
# python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python 3 interpreter gendyn's Python modules are built for")
endif()

# Script mode (the build runs it): writes GENDYN_PARAMS_OUT, one GENDYN_PARAM(name) per symbolic
# parameter of the generated <name>_model.hpp GENDYN_PARAMS_HEADER (its `struct Params` members
# `double name = value;`; the derived array d[] is not one).
if(CMAKE_SCRIPT_MODE_FILE AND GENDYN_PARAMS_HEADER)
  file(STRINGS "${GENDYN_PARAMS_HEADER}" lines)
  set(inside FALSE)
  set(text "// The symbolic parameters of ${GENDYN_PARAMS_HEADER} (gendyn_add_python_module).\n")
  foreach(line IN LISTS lines)
    if(line MATCHES "^struct Params {")
      set(inside TRUE)
    elseif(inside AND line MATCHES "^};")
      break()
    elseif(inside AND line MATCHES "^  double ([A-Za-z_][A-Za-z0-9_]*) = ")
      string(APPEND text "GENDYN_PARAM(${CMAKE_MATCH_1})\n")
    endif()
  endforeach()
  file(CONFIGURE OUTPUT "${GENDYN_PARAMS_OUT}" CONTENT "${text}" @ONLY)  # unchanged: left alone
  return()
endif()

# Finds Python 3 and pybind11; <out_var> is TRUE when both are there (else a status message says
# what is missing). For a project's tests: gendyn_add_python_module itself requires them.
macro(gendyn_find_python out_var)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(${out_var} TRUE)
  else()
    set(${out_var} FALSE)
    message(STATUS "gendyn: Python 3 development files or pybind11 not found (Debian: python3-dev pybind11-dev)")
  endif()
endmacro()

function(gendyn_add_python_module target model)
  cmake_parse_arguments(ARG "" "MODULE" "" ${ARGN})
  if(NOT TARGET ${model})
    gendyn_add_model(${target}_kernels "${model}" ${ARG_UNPARSED_ARGUMENTS})
    set(model ${target}_kernels)
  elseif(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "gendyn_add_python_module(${target}): unexpected arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  get_target_property(name ${model} GENDYN_MODEL_NAME)
  get_target_property(namespace ${model} GENDYN_MODEL_NAMESPACE)
  get_target_property(dir ${model} GENDYN_MODEL_OUTPUT_DIR)
  if(NOT name)
    message(FATAL_ERROR "gendyn_add_python_module(${target}): ${model} is not a target of gendyn_add_model")
  endif()
  get_target_property(precision ${model} GENDYN_MODEL_PRECISION)
  if(precision STREQUAL "float")  # the bindings hand NumPy float64 arrays to the kernels
    message(FATAL_ERROR "gendyn_add_python_module(${target}): ${model} has float kernels (PRECISION float); "
                        "the Python bindings take double kernels (expected a model without PRECISION float)")
  endif()
  if(NOT ARG_MODULE)
    set(ARG_MODULE ${name})
  endif()
  gendyn_find_python(found)
  if(NOT found)
    message(FATAL_ERROR "gendyn_add_python_module(${target}) needs Python 3 and pybind11")
  endif()

  set(work "${CMAKE_CURRENT_BINARY_DIR}/gendyn_python/${target}")
  set(GENDYN_PY_NAME ${name})
  set(GENDYN_PY_NAMESPACE ${namespace})
  set(GENDYN_PY_MODULE ${ARG_MODULE})
  set(GENDYN_PY_PARAMS_INC "${work}/${name}_params.inc")
  configure_file("${CMAKE_CURRENT_FUNCTION_LIST_DIR}/gendyn_python_module.cpp.in" "${work}/${ARG_MODULE}.cpp" @ONLY)
  add_custom_command(
    OUTPUT "${GENDYN_PY_PARAMS_INC}"
    COMMAND ${CMAKE_COMMAND} -DGENDYN_PARAMS_HEADER=${dir}/${name}_model.hpp -DGENDYN_PARAMS_OUT=${GENDYN_PY_PARAMS_INC}
            -P "${CMAKE_CURRENT_FUNCTION_LIST_FILE}"
    DEPENDS "${dir}/${name}_model.hpp" "${CMAKE_CURRENT_FUNCTION_LIST_FILE}"
    COMMENT "gendyn: the parameters of ${name} for Python"
    VERBATIM)
  # NO_EXTRAS: no LTO (the kernels library is not built for it) and no strip.
  pybind11_add_module(${target} MODULE NO_EXTRAS "${work}/${ARG_MODULE}.cpp" "${GENDYN_PY_PARAMS_INC}")
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${ARG_MODULE})
  target_link_libraries(${target} PRIVATE ${model})
  add_dependencies(${target} ${model})
  set_target_properties(${model} PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into a shared module
endfunction()
