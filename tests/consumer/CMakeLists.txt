# A user's project: find the installed gendyn, generate a model's kernels at build time, use them.
cmake_minimum_required(VERSION 3.25)
project(gendyn_consumer LANGUAGES CXX)
find_package(gendyn 0.1 REQUIRED)
gendyn_add_model(arm_kernels ${MODEL} NAMESPACE my::arm)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE arm_kernels)
