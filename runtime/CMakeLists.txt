# The fixed-rate runtime: header-only templates over a generated model's `Kernels` binding
# (see the umbrella header NAME.hpp), so switching a model is a template argument.
find_package(Threads REQUIRED)
add_library(gendyn_runtime INTERFACE)
add_library(gendyn::runtime ALIAS gendyn_runtime)
set_target_properties(gendyn_runtime PROPERTIES EXPORT_NAME runtime)
# The headers as a file set: the include directory in the build, installed with the target
# (include/runtime/...) and exported with it.
file(GLOB_RECURSE runtime_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/runtime/*.hpp)
target_sources(gendyn_runtime INTERFACE FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include FILES ${runtime_headers})
target_compile_features(gendyn_runtime INTERFACE cxx_std_20)
target_link_libraries(gendyn_runtime INTERFACE Threads::Threads)

# ComediDaq (runtime/io/comedi_daq.hpp): a compiled backend on libcomedi, only where it is found.
find_library(COMEDI_LIBRARY comedi)
find_path(COMEDI_INCLUDE_DIR comedilib.h)
if(COMEDI_LIBRARY AND COMEDI_INCLUDE_DIR)
  add_library(gendyn_runtime_comedi STATIC src/io/comedi_daq.cpp)
  add_library(gendyn::runtime_comedi ALIAS gendyn_runtime_comedi)
  set_target_properties(gendyn_runtime_comedi PROPERTIES EXPORT_NAME runtime_comedi)
  target_include_directories(gendyn_runtime_comedi PRIVATE ${COMEDI_INCLUDE_DIR})
  # libcomedi by its path here only; the installed package finds it again (gendynConfig.cmake).
  target_link_libraries(gendyn_runtime_comedi PUBLIC gendyn_runtime PRIVATE $<BUILD_INTERFACE:${COMEDI_LIBRARY}>)
  gendyn_warnings(gendyn_runtime_comedi)
  message(STATUS "gendyn runtime: libcomedi found (${COMEDI_LIBRARY}), building gendyn::runtime_comedi")
else()
  message(STATUS "gendyn runtime: libcomedi not found, gendyn::runtime_comedi (ComediDaq) is not built")
endif()
