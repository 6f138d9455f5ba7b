# The fixed-rate runtime: header-only templates over a generated model's `Kernels` binding
# (see the umbrella header NAME.hpp), so switching a model is a template argument.
find_package(Threads REQUIRED)
add_library(gendyn_runtime INTERFACE)
add_library(gendyn::runtime ALIAS gendyn_runtime)
target_include_directories(gendyn_runtime INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(gendyn_runtime INTERFACE cxx_std_20)
target_link_libraries(gendyn_runtime INTERFACE Threads::Threads)
