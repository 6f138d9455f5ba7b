# A user's project: gendyn from its installed package (find_package) or, given GENDYN_SOURCE_DIR,
# from its source tree (add_subdirectory); kernels generated at build time from a YAML model, a
# URDF, and a YAML model on that URDF; one program using them and the runtime (gendyn::runtime) in
# a simulated servo loop (run.cmake drives it).
cmake_minimum_required(VERSION 3.25)
project(gendyn_consumer LANGUAGES CXX)
if(GENDYN_SOURCE_DIR)
  add_subdirectory(${GENDYN_SOURCE_DIR} gendyn-build EXCLUDE_FROM_ALL)  # builds only what is used
else()
  find_package(gendyn 0.1 REQUIRED)
endif()
gendyn_add_model(arm_kernels ${MODEL} NAMESPACE my::arm)
gendyn_add_model(urdf_arm_kernels ${MODELS_DIR}/consumer_arm.urdf)              # named by <robot name>
gendyn_add_model(payload_arm_kernels ${MODELS_DIR}/consumer_arm_payload.yaml)   # urdf: consumer_arm.urdf
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE arm_kernels urdf_arm_kernels payload_arm_kernels gendyn::runtime)
