# The generator: a library (gendyn::core) and the command-line tool (gendyn::gendyn).
add_library(gendyn_core STATIC
  src/model/expr.cpp
  src/model/load.cpp
  src/ir/graph.cpp
  src/ir/rewrite.cpp
  src/sym/derive.cpp
  src/sym/lower.cpp
  src/passes/fold_constants.cpp
  src/passes/rewrite_trig.cpp
  src/passes/factor_sums.cpp
  src/passes/cse_pairs.cpp
  src/passes/pythagorean.cpp
  src/passes/hoist_params.cpp
  src/passes/count_ops.cpp
  src/passes/pipeline.cpp
  src/emit/cpp_emitter.cpp
  src/emit/write_files.cpp
  src/export/common.cpp
  src/export/mjcf.cpp
  src/export/urdf.cpp
  src/driver.cpp)
add_library(gendyn::core ALIAS gendyn_core)
target_include_directories(gendyn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gendyn_core PUBLIC PkgConfig::GINAC fmt::fmt PRIVATE yaml-cpp Eigen3::Eigen)
target_compile_features(gendyn_core PUBLIC cxx_std_20)
gendyn_warnings(gendyn_core)

add_executable(gendyn src/cli/main.cpp)
add_executable(gendyn::gendyn ALIAS gendyn)
target_link_libraries(gendyn PRIVATE gendyn_core CLI11::CLI11)
gendyn_warnings(gendyn)
