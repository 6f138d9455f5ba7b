cmake_minimum_required(VERSION 3.25)
# Builds and runs the consumer project (tests/consumer) and checks gendyn_add_model's build
# integration. MODE=package installs the gendyn build BUILD into a prefix and finds it with
# find_package; MODE=subdirectory builds gendyn from GENDYN_SOURCE with add_subdirectory.
# GENERATOR picks the consumer's CMake generator (default: CMake's). Checks that
#  - the program builds and runs (a YAML model, a URDF, a YAML model on that URDF), and with
#    gendyn::runtime a simulated servo loop on the URDF arm tracks its move within 2 mrad;
#  - gendyn writes exactly the files gendyn_add_model declares;
#  - editing the URDF regenerates both models read from it (the YAML one through gendyn's
#    depfile) and only those, and the program sees the change;
#  - a build with nothing changed runs no generator.
# The models are copied into WORK first: the test edits them.
if(NOT MODE)
  set(MODE package)
endif()
file(REMOVE_RECURSE ${WORK})
file(COPY ${SRC}/consumer_arm.urdf ${SRC}/consumer_arm_payload.yaml DESTINATION ${WORK}/models)
set(urdf ${WORK}/models/consumer_arm.urdf)

set(configure -S ${SRC} -B ${WORK}/build -DCMAKE_BUILD_TYPE=Release -DMODEL=${MODEL} -DMODELS_DIR=${WORK}/models)
if(GENERATOR)
  list(APPEND configure -G ${GENERATOR})
endif()
if(MODE STREQUAL "package")
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install failed")
  endif()
  list(APPEND configure -DCMAKE_PREFIX_PATH=${WORK}/prefix)
  file(GLOB_RECURSE add_model ${WORK}/prefix/*/GendynAddModel.cmake)
elseif(MODE STREQUAL "subdirectory")
  list(APPEND configure -DGENDYN_SOURCE_DIR=${GENDYN_SOURCE})
  set(add_model ${GENDYN_SOURCE}/cmake/GendynAddModel.cmake)
else()
  message(FATAL_ERROR "MODE is package or subdirectory, not '${MODE}'")
endif()
include(${add_model})  # the gendyn_add_model the consumer uses, for its list of files

execute_process(COMMAND ${CMAKE_COMMAND} ${configure} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "consumer configure failed")
endif()

# Builds the consumer, runs it; `log` gets the build's output, `run` the program's.
function(build_and_run log run)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build --parallel 2 RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer build failed:\n${out}")
  endif()
  execute_process(COMMAND ${WORK}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE printed)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer program failed (${rc}):\n${printed}")
  endif()
  set(${log} "${out}" PARENT_SCOPE)
  set(${run} "${printed}" PARENT_SCOPE)
endfunction()

# The lines "<model>: M[0] = ..." of the program's output.
function(m0_of printed model out_var)
  string(REGEX MATCH "(^|\n)${model}: M\\[0\\] = [^\n]*" line "${printed}")
  if(NOT line)
    message(FATAL_ERROR "the consumer printed no M[0] of ${model}:\n${printed}")
  endif()
  set(${out_var} "${line}" PARENT_SCOPE)
endfunction()

function(regenerated log model out_var)
  if(log MATCHES "generating kernels for ${model}([^A-Za-z0-9_]|$)")
    set(${out_var} TRUE PARENT_SCOPE)
  else()
    set(${out_var} FALSE PARENT_SCOPE)
  endif()
endfunction()

build_and_run(log first)
message(STATUS "${first}")

foreach(name report_rrr consumer_arm consumer_arm_payload)
  _gendyn_model_files(${name} declared)
  file(GLOB written RELATIVE ${WORK}/build/gendyn/${name} ${WORK}/build/gendyn/${name}/*)
  list(SORT declared)
  list(SORT written)
  if(NOT declared STREQUAL written)
    message(FATAL_ERROR "gendyn wrote ${written}\nbut gendyn_add_model declares ${declared}")
  endif()
endforeach()
file(READ ${WORK}/build/gendyn/consumer_arm_payload/consumer_arm_payload_model.hpp header_before)

# Edit the URDF (the upper arm's mass): both models read from it regenerate, the YAML one only
# through the depfile (it is not among its DEPENDS); report_rrr does not.
file(READ ${urdf} text)
string(REPLACE "<mass value=\"1.5\"/>" "<mass value=\"1.75\"/>" edited "${text}")
if(edited STREQUAL text)
  message(FATAL_ERROR "the test's edit of ${urdf} changed nothing")
endif()
file(WRITE ${urdf} "${edited}")
build_and_run(log second)
foreach(model consumer_arm consumer_arm_payload)
  regenerated("${log}" ${model} ran)
  m0_of("${first}" ${model} before)
  m0_of("${second}" ${model} after)
  if(NOT ran OR before STREQUAL after)
    message(FATAL_ERROR "editing the URDF did not regenerate ${model} (${before} then ${after}):\n${log}")
  endif()
endforeach()
regenerated("${log}" report_rrr ran)
if(ran)
  message(FATAL_ERROR "editing the URDF regenerated report_rrr:\n${log}")
endif()
file(READ ${WORK}/build/gendyn/consumer_arm_payload/consumer_arm_payload_model.hpp header_after)
if(header_before STREQUAL header_after)
  message(FATAL_ERROR "consumer_arm_payload_model.hpp did not change with the URDF")
endif()

build_and_run(log third)
if(log MATCHES "gendyn: generating")
  message(FATAL_ERROR "a build with nothing changed ran the generator:\n${log}")
endif()
message(STATUS "consumer (${MODE} ${GENERATOR}): regenerated on the URDF edit, not otherwise")
