# cmake/GendynManifest.cmake (what gendyn_add_model() reads) must be what `gendyn --manifest`
# prints from the kernel registry now (GENDYN: the executable; SRC: the source tree).
execute_process(COMMAND ${GENDYN} --manifest OUTPUT_VARIABLE fresh RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gendyn --manifest failed (exit ${rc})")
endif()
file(READ ${SRC}/cmake/GendynManifest.cmake kept)
if(NOT fresh STREQUAL kept)
  message(FATAL_ERROR "cmake/GendynManifest.cmake is stale; run scripts/regenerate.sh. gendyn --manifest prints:\n${fresh}")
endif()
message(STATUS "cmake/GendynManifest.cmake is current")
