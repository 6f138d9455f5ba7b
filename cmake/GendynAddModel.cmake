# gendyn_add_model(<target> <model.yaml> [NAME <name>] [NAMESPACE <ns>] [OUTPUT_DIR <dir>]
#                  [PASSES <list>] [EXTRA_ARGS <gendyn options>...])
#
# Generates the kernels of <model.yaml> at build time into OUTPUT_DIR (default
# ${CMAKE_CURRENT_BINARY_DIR}/gendyn/<name>) and adds a static library <target> with them, whose
# include directory holds <name>.hpp. The kernels are regenerated when the YAML or the generator
# changes. <name> is the model's `name:`; it is read from the file unless NAME is given, in which case
# the files (and the default namespace) are named NAME, so one model can be generated twice
# (e.g. EXTRA_ARGS --expand for the raw variant) into one program.
function(gendyn_add_model target yaml)
  cmake_parse_arguments(ARG "" "NAME;NAMESPACE;OUTPUT_DIR;PASSES" "EXTRA_ARGS" ${ARGN})
  set(extra ${ARG_EXTRA_ARGS})
  if(ARG_NAME)
    list(APPEND extra --name ${ARG_NAME})
  endif()
  get_filename_component(yaml "${yaml}" ABSOLUTE)
  if(NOT ARG_NAME)
    file(STRINGS "${yaml}" name_line REGEX "^name:[ \t]*[A-Za-z_][A-Za-z0-9_]*" LIMIT_COUNT 1)
    string(REGEX REPLACE "^name:[ \t]*([A-Za-z_][A-Za-z0-9_]*).*" "\\1" ARG_NAME "${name_line}")
    if(NOT ARG_NAME)
      message(FATAL_ERROR "gendyn_add_model: cannot read `name:` from ${yaml}; pass NAME")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${yaml}")
  endif()
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/gendyn/${ARG_NAME}")
  endif()
  set(n ${ARG_NAME})
  set(headers ${n}.hpp ${n}_model.hpp ${n}_eigen.hpp ${n}_transforms.hpp ${n}_kinematics.hpp ${n}_dynamics.hpp
              ${n}_inverse_dynamics.hpp ${n}_forward_dynamics.hpp ${n}_regressor.hpp)
  set(sources ${n}_transforms.cpp ${n}_kinematics.cpp ${n}_dynamics.cpp ${n}_inverse_dynamics.cpp
              ${n}_forward_dynamics.cpp ${n}_regressor.cpp)
  list(TRANSFORM headers PREPEND "${ARG_OUTPUT_DIR}/")
  list(TRANSFORM sources PREPEND "${ARG_OUTPUT_DIR}/")
  if(ARG_NAMESPACE)
    list(APPEND extra --namespace ${ARG_NAMESPACE})
  endif()
  if(ARG_PASSES)
    list(APPEND extra --passes=${ARG_PASSES})
  endif()
  add_custom_command(
    OUTPUT ${headers} ${sources}
    COMMAND ${GENDYN_EXECUTABLE_TARGET} "${yaml}" -o "${ARG_OUTPUT_DIR}" ${extra}
    # The generator leaves unchanged files untouched; touch them so the build sees them current.
    COMMAND ${CMAKE_COMMAND} -E touch_nocreate ${headers} ${sources}
    DEPENDS "${yaml}" ${GENDYN_EXECUTABLE_TARGET}
    COMMENT "gendyn: generating kernels for ${n}"
    VERBATIM)
  add_library(${target} STATIC ${sources} ${headers})
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${ARG_OUTPUT_DIR}>")
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
