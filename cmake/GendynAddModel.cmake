# gendyn_add_model(<target> <model> [NAME <name>] [NAMESPACE <ns>] [OUTPUT_DIR <dir>] [TIP <link>]
#                  [PASSES <list>] [BATCH] [PRECISION double|float] [EXTRA_ARGS <gendyn options>...])
#
# Generates the kernels of <model>, a YAML model or a URDF (a file name ending in .urdf), at build
# time into OUTPUT_DIR (default ${CMAKE_CURRENT_BINARY_DIR}/gendyn/<name>) and adds a static library
# <target> with them, whose include directory holds <name>.hpp. The kernels are regenerated when the
# generator or any file the model is read from changes: the model and, for a YAML model on a URDF
# (`urdf: file.urdf`), that URDF. gendyn lists them in a depfile (--depfile) that the build tool
# reads (add_custom_command DEPFILE), so no list of them is kept here.
#
# <name> is NAME if given, else the YAML's `name:`, else (URDF input, or a YAML on a URDF without
# `name:`) the URDF's <robot name="...">; it names the files and the default namespace. NAME lets one
# model be generated twice (e.g. EXTRA_ARGS --expand for the raw variant) into one program. TIP is
# the tool link of a URDF (gendyn --tip; a YAML on a URDF says `tip:` itself). BATCH adds the
# batched kernels, NAME::batch::KERNEL(n, ...) in <name>_batch.hpp (gendyn --batch). PRECISION float
# makes every kernel take and compute floats (gendyn --precision float; the runtime's templates take
# double kernels only, so such a model has no NAME::Kernels binding). The target's
# properties GENDYN_MODEL_NAME, GENDYN_MODEL_NAMESPACE, GENDYN_MODEL_OUTPUT_DIR and
# GENDYN_MODEL_PRECISION say which.
#
# Works alike with find_package(gendyn) (the installed gendyn::gendyn) and add_subdirectory(gendyn)
# (the gendyn::gendyn built alongside); GENDYN_EXECUTABLE_TARGET overrides the generator.
include("${CMAKE_CURRENT_LIST_DIR}/GendynManifest.cmake")
set_property(GLOBAL PROPERTY GENDYN_MODEL_FILES ${GENDYN_MODEL_FILES})

function(gendyn_add_model target model)
  cmake_parse_arguments(ARG "BATCH" "NAME;NAMESPACE;OUTPUT_DIR;PASSES;TIP;PRECISION" "EXTRA_ARGS" ${ARGN})
  get_filename_component(model "${model}" ABSOLUTE)
  if(NOT EXISTS "${model}")
    message(FATAL_ERROR "gendyn_add_model(${target}): no model file ${model}")
  endif()
  if(NOT ARG_NAME)
    _gendyn_model_name("${model}" ARG_NAME)
  endif()
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/gendyn/${ARG_NAME}")
  endif()
  get_filename_component(ARG_OUTPUT_DIR "${ARG_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(gendyn gendyn::gendyn)
  if(GENDYN_EXECUTABLE_TARGET)
    set(gendyn ${GENDYN_EXECUTABLE_TARGET})
  endif()

  # --name always: the files are then named as listed below even if reading the name here and
  # gendyn's loader ever disagreed (and it is a no-op when they agree).
  set(args --name ${ARG_NAME} ${ARG_EXTRA_ARGS})
  if(ARG_NAMESPACE)
    list(APPEND args --namespace ${ARG_NAMESPACE})
  endif()
  if(ARG_PASSES)
    list(APPEND args --passes=${ARG_PASSES})
  endif()
  if(ARG_TIP)
    list(APPEND args --tip ${ARG_TIP})
  endif()
  if(ARG_BATCH)
    list(APPEND args --batch)
  endif()
  if(ARG_PRECISION AND NOT ARG_PRECISION MATCHES "^(double|float)$")
    message(FATAL_ERROR "gendyn_add_model(${target}): PRECISION ${ARG_PRECISION} (expected double or float)")
  endif()
  if(ARG_PRECISION)
    list(APPEND args --precision ${ARG_PRECISION})
  endif()
  _gendyn_model_files(${ARG_NAME} files)
  list(TRANSFORM files PREPEND "${ARG_OUTPUT_DIR}/")
  # Beside the output directory, named by the (unique) target; absolute, as are the paths gendyn
  # writes into it, so it reads the same under either setting of CMP0116.
  set(depfile "${CMAKE_CURRENT_BINARY_DIR}/gendyn/${target}.d")

  # CMP0116 NEW (always so for Makefile generators): Ninja gets the depfile through CMake's
  # transformation, whatever policy version the calling project sets.
  cmake_policy(PUSH)
  cmake_policy(SET CMP0116 NEW)
  add_custom_command(
    OUTPUT ${files}
    COMMAND ${gendyn} "${model}" -o "${ARG_OUTPUT_DIR}" --depfile "${depfile}" ${args}
    # The generator leaves unchanged files untouched; touch them so the build sees them current.
    COMMAND ${CMAKE_COMMAND} -E touch_nocreate ${files}
    DEPENDS "${model}" ${gendyn}
    DEPFILE "${depfile}"
    COMMENT "gendyn: generating kernels for ${ARG_NAME}"
    VERBATIM)
  cmake_policy(POP)
  add_library(${target} STATIC ${files})
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${ARG_OUTPUT_DIR}>")
  target_compile_features(${target} PUBLIC cxx_std_20)
  # What gendyn_add_python_module (GendynAddPythonModule.cmake) needs to know of the model.
  set(namespace ${ARG_NAME})
  if(ARG_NAMESPACE)
    set(namespace ${ARG_NAMESPACE})
  endif()
  if(NOT ARG_PRECISION)
    set(ARG_PRECISION double)
  endif()
  set_target_properties(${target} PROPERTIES GENDYN_MODEL_NAME ${ARG_NAME} GENDYN_MODEL_NAMESPACE ${namespace}
                                             GENDYN_MODEL_OUTPUT_DIR "${ARG_OUTPUT_DIR}" GENDYN_MODEL_PRECISION ${ARG_PRECISION})
endfunction()

# The files gendyn writes for a model <name>, sorted as gendyn's depfile lists them (Ninja wants
# its first target, <name>.hpp, to be the custom command's first OUTPUT): the manifest that
# `gendyn --manifest` writes from its kernel registry (GendynManifest.cmake, beside this file and
# installed with it; the test manifest_is_current keeps it current). It is read rather than asked
# of gendyn because the list is needed at configure time, when in an add_subdirectory build gendyn
# is not built yet. The set depends on the name only: gendyn writes every file whichever kernels
# are chosen (a family left out is an empty header). tests/consumer checks it against what gendyn
# writes.
function(_gendyn_model_files name out_var)
  get_property(manifest GLOBAL PROPERTY GENDYN_MODEL_FILES)
  set(files "")
  foreach(f ${manifest})
    string(REPLACE "@NAME@" "${name}" f "${f}")
    list(APPEND files "${f}")
  endforeach()
  list(SORT files)
  set(${out_var} ${files} PARENT_SCOPE)
endfunction()

# The model's name, as gendyn would take it (see gendyn_add_model); re-configures when the files it
# is read from change. Only the simple forms are read: anything else asks for NAME.
function(_gendyn_model_name model out_var)
  set(identifier "[A-Za-z_][A-Za-z0-9_]*")
  if(model MATCHES "\\.urdf$")
    set(urdf "${model}")
  else()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${model}")
    file(STRINGS "${model}" name_line REGEX "^name:" LIMIT_COUNT 1)
    if(name_line MATCHES "^name:[ \t]*[\"']?(${identifier})[\"']?[ \t]*(#.*)?$")
      set(${out_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
      return()
    endif()
    # No (plain) `name:`: a model on a URDF takes the URDF's name.
    file(STRINGS "${model}" urdf_line REGEX "^urdf:" LIMIT_COUNT 1)
    if(NOT name_line AND urdf_line MATCHES "^urdf:[ \t]*[\"']?([^\"'#]*[^\"'# \t])[\"']?[ \t]*(#.*)?$")
      get_filename_component(dir "${model}" DIRECTORY)
      get_filename_component(urdf "${CMAKE_MATCH_1}" ABSOLUTE BASE_DIR "${dir}")
    endif()
  endif()
  if(urdf AND EXISTS "${urdf}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${urdf}")
    file(READ "${urdf}" xml)
    string(REGEX REPLACE "<!--([^-]|-[^-])*-->" "" xml "${xml}")  # a comment may show <robot ...>
    string(REGEX MATCH "<robot[ \t\r\n][^>]*" robot "${xml}")
    if(robot MATCHES "[ \t\r\n]name[ \t\r\n]*=[ \t\r\n]*(\"([^\"]*)\"|'([^']*)')")
      set(name "${CMAKE_MATCH_2}${CMAKE_MATCH_3}")
      if(NOT name MATCHES "^${identifier}$")
        # As gendyn names such a robot (other characters become _, a leading digit gets robot_);
        # a name that is still no usable identifier (a keyword) makes gendyn reject --name: NAME.
        string(REGEX REPLACE "[^A-Za-z0-9_]" "_" id "${name}")
        if(NOT id MATCHES "^[A-Za-z_]")
          set(id "robot_${id}")
        endif()
        message(STATUS "gendyn_add_model: robot name '${name}' is not a C++ identifier; the kernels are named '${id}' (NAME chooses)")
        set(name "${id}")
      endif()
      set(${out_var} ${name} PARENT_SCOPE)
      return()
    endif()
  endif()
  message(FATAL_ERROR "gendyn_add_model: cannot read the model's name from ${model}; pass NAME")
endfunction()
