# The generator: a library (gendyn::core) and the command-line tool (gendyn::gendyn).
add_library(gendyn_core STATIC
  src/model/expr.cpp
  src/model/load.cpp
  src/model/load_urdf.cpp
  src/ir/graph.cpp
  src/ir/lanes.cpp
  src/ir/rewrite.cpp
  src/ir/derivative.cpp
  src/ir/linear_solve.cpp
  src/sym/quantities.cpp
  src/sym/coupling.cpp
  src/sym/frames.cpp
  src/sym/inertia.cpp
  src/sym/regroup.cpp
  src/sym/jacobians.cpp
  src/sym/centroidal.cpp
  src/sym/crba.cpp
  src/sym/rnea.cpp
  src/sym/derive.cpp
  src/sym/lower.cpp
  src/sym/lower_centroidal.cpp
  src/sym/lower_kinematics.cpp
  src/sym/lower_dynamics.cpp
  src/sym/lower_forward_dynamics.cpp
  src/sym/regressor.cpp
  src/sym/ik.cpp
  src/sym/aba.cpp
  src/sym/trig_reduce.cpp
  src/passes/fold_constants.cpp
  src/passes/rewrite_trig.cpp
  src/passes/factor_sums.cpp
  src/passes/cse_pairs.cpp
  src/passes/pair_lanes.cpp
  src/passes/pythagorean.cpp
  src/passes/hoist_params.cpp
  src/passes/count_ops.cpp
  src/passes/pipeline.cpp
  src/emit/batch.cpp
  src/emit/precision.cpp
  src/emit/schedule.cpp
  src/emit/trig.cpp
  src/emit/cpp_emitter.cpp
  src/emit/write_files.cpp
  src/emit/wrap.cpp
  src/export/common.cpp
  src/export/mjcf.cpp
  src/export/urdf.cpp
  src/kernels/registry.cpp
  src/kernels/kernel_set.cpp
  src/driver.cpp)
add_library(gendyn::core ALIAS gendyn_core)
target_include_directories(gendyn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gendyn_core PUBLIC PkgConfig::GINAC fmt::fmt PRIVATE yaml-cpp Eigen3::Eigen)
# URDF input (src/model/load_urdf.cpp): urdfdom (liburdfdom-dev) and its console_bridge logger,
# found directly (Debian's urdfdom-config.cmake sits outside the default search path on some setups).
find_library(GENDYN_URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
find_path(GENDYN_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h REQUIRED)
find_library(GENDYN_CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_path(GENDYN_CONSOLE_BRIDGE_INCLUDE_DIR console_bridge/console.h REQUIRED)
target_include_directories(gendyn_core SYSTEM PRIVATE ${GENDYN_URDFDOM_INCLUDE_DIR} ${GENDYN_CONSOLE_BRIDGE_INCLUDE_DIR})
target_link_libraries(gendyn_core PRIVATE ${GENDYN_URDFDOM_MODEL_LIBRARY} ${GENDYN_CONSOLE_BRIDGE_LIBRARY})
target_compile_features(gendyn_core PUBLIC cxx_std_20)
gendyn_warnings(gendyn_core)

add_executable(gendyn src/cli/main.cpp)
add_executable(gendyn::gendyn ALIAS gendyn)
target_link_libraries(gendyn PRIVATE gendyn_core CLI11::CLI11)
gendyn_warnings(gendyn)
