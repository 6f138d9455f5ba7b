# Benchmarks (Google Benchmark). Speed is measured here, never asserted in unit tests: every
# figure these programs print is also given as a ratio against a baseline measured in the same run.
#
#   bench_kernels     ns per call of every generated kernel of five models, three variants each
#                     (raw = fully expanded sum of products; alg = the report's "after algebraic
#                     simplification": expanded, trig-reduced to multiple-angle sin/cos as
#                     Mathematica did, constant folding only; final = default pipeline), plus a
#                     hand-written numeric Newton-Euler in Eigen
#   bench_simulation  the source report's 1000 Hz x 10 s simulation of its model 3 (report_rrr)
#   bench_loop        runtime::core::FixedRateLoop in simulated time: the loop's overhead per cycle,
#                     and a full control cycle (converters, safety, computed torque, RK4 plant,
#                     ring log) for report_rrr and ur3 against the generated kernels it calls
#   bench_peers       gendyn's final kernels against KDL, MuJoCo and the numeric Newton-Euler
#                     (ur3 and its first three joints), when KDL and MuJoCo are installed
#   bench_derived     the kernels beyond M, V, G, F (Jacobians, Coriolis matrix, forward dynamics,
#                     derivatives, regressors) against inverse dynamics and against assembling the
#                     same result from the core kernels, for report_rrr, puma3_simplified and ur3
#   bench_tree        the dual-arm torso dual_ur3 (a fixed-base tree) against the numeric tree
#                     baseline, KDL's TreeIdSolver_RNE and MuJoCo
#   bench_floating    Solo-12 and a TALOS-class humanoid on a floating base against the numeric
#                     tree baseline and MuJoCo's free joint
#   bench_placement_K the floating-base kernels and the numeric tree baseline, one object linked at
#                     eight layouts (K = 0..7); bench/placement.sh gives medians over them
#   bench_batch       the batched kernels (gendyn --batch) of ur3, report_rrr and puma3_simplified
#                     over 1024 states against their single-state kernels, ns per state, and how
#                     close each comes to its operation-count bound
#   loop_jitter       (not Google Benchmark) the real loop on MonotonicClock at 1 kHz: wakeup
#                     latency and period error; scripts/jitter.sh runs it beside cyclictest
#
# See bench/README.md.

find_package(benchmark REQUIRED)

# Optimisation for everything built here (the bench programs and the kernel libraries they
# generate). CMake's Release is -O3; the figures in bench/README.md are for -O2, which comes last
# on the command line and so wins. Set to "" to use the build type's flags unchanged.
set(GENDYN_BENCH_OPT_FLAGS "-O2" CACHE STRING "Optimisation flags for the benchmark targets")
option(GENDYN_BENCH_NATIVE "Compile the benchmark targets with -march=native" OFF)
# The fully expanded (raw) kernels of the 6-DOF ur3 are ~1.3 MB of C++ that take ~3 min and ~1 GB
# per file to compile at -O2; they are left out unless asked for.
option(GENDYN_BENCH_UR3_RAW "Also build the raw (fully expanded) ur3 kernels (slow to compile)" OFF)

set(bench_flags)
if(GENDYN_BENCH_OPT_FLAGS)
  separate_arguments(bench_flags UNIX_COMMAND "${GENDYN_BENCH_OPT_FLAGS}")
endif()
if(GENDYN_BENCH_NATIVE)
  list(APPEND bench_flags -march=native)
endif()

function(gendyn_bench_flags target)
  gendyn_warnings(${target})
  target_compile_options(${target} PRIVATE ${bench_flags})
endfunction()

set(models_dir ${PROJECT_SOURCE_DIR}/models)
set(bench_models report_rrp_parallel report_rrp_perpendicular report_rrr puma3_simplified ur3)

# Three variants of every model, each with its own file prefix and namespace (X_raw, X_alg, X_final).
# alg is the report's Mathematica stage: the expanded form trig-reduced (sin T2 cos T2 -> sin(2 T2)/2),
# printed as a tree so every multiple-angle sin/cos stays a call, constants folded. Trig-reducing
# ur3's 6-DOF expansion takes the generator ~60-70 s and ~400 MB per build, so ur3's alg stays the
# shared DAG with constant folding only.
set(kernel_libs)
foreach(m IN LISTS bench_models)
  if(NOT m STREQUAL "ur3" OR GENDYN_BENCH_UR3_RAW)
    gendyn_add_model(bench_${m}_raw ${models_dir}/${m}.yaml NAME ${m}_raw PASSES none EXTRA_ARGS --expand --tree --no-regroup --kernels=none)
    list(APPEND kernel_libs bench_${m}_raw)
  endif()
  if(m STREQUAL "ur3")
    gendyn_add_model(bench_${m}_alg ${models_dir}/${m}.yaml NAME ${m}_alg PASSES fold EXTRA_ARGS --no-regroup --kernels=none)
  else()
    gendyn_add_model(bench_${m}_alg ${models_dir}/${m}.yaml NAME ${m}_alg PASSES fold
                     EXTRA_ARGS --expand --trig-reduce --tree --no-regroup --kernels=none)
  endif()
  gendyn_add_model(bench_${m}_final ${models_dir}/${m}.yaml NAME ${m}_final BATCH)
  list(APPEND kernel_libs bench_${m}_alg bench_${m}_final)
endforeach()
foreach(lib IN LISTS kernel_libs)
  gendyn_bench_flags(${lib})
endforeach()

# The numeric baseline: a recursive Newton-Euler on fixed-size Eigen types, parameters read with
# the generator's own model loader (gendyn::core), no code shared with the generator's derivation.
add_library(gendyn_bench_rne STATIC rne.cpp)
target_link_libraries(gendyn_bench_rne PUBLIC gendyn::core Eigen3::Eigen)
target_include_directories(gendyn_bench_rne PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
gendyn_bench_flags(gendyn_bench_rne)
# Its tree equivalent (RNEA, CRBA, ABA over a kinematic tree, fixed or floating base), the numeric
# baseline of bench_tree and bench_floating. Its interface has no vectorisable Eigen type, so it may
# be built with -march=native while bench_tree stays baseline x86-64.
add_library(gendyn_bench_rne_tree STATIC rne_tree.cpp)
target_link_libraries(gendyn_bench_rne_tree PUBLIC gendyn::core Eigen3::Eigen)
target_include_directories(gendyn_bench_rne_tree PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
gendyn_bench_flags(gendyn_bench_rne_tree)

add_executable(bench_kernels bench_kernels.cpp trig_floor.cpp)
target_link_libraries(bench_kernels PRIVATE gendyn_bench_rne benchmark::benchmark ${kernel_libs})
target_include_directories(bench_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_kernels PRIVATE
  GENDYN_BENCH_MODELS_DIR="${models_dir}"
  GENDYN_BENCH_HAVE_UR3_RAW=$<BOOL:${GENDYN_BENCH_UR3_RAW}>)
gendyn_bench_flags(bench_kernels)

add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE benchmark::benchmark
  bench_report_rrr_raw bench_report_rrr_alg bench_report_rrr_final)
target_include_directories(bench_simulation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gendyn_bench_flags(bench_simulation)

add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE benchmark::benchmark gendyn::runtime bench_report_rrr_final bench_ur3_final)
target_include_directories(bench_loop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gendyn_bench_flags(bench_loop)

add_executable(bench_derived bench_derived.cpp)
target_link_libraries(bench_derived PRIVATE benchmark::benchmark gendyn::runtime
  bench_report_rrr_final bench_puma3_simplified_final bench_ur3_final)
target_include_directories(bench_derived PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gendyn_bench_flags(bench_derived)

# The float kernels of the same three models (gendyn --precision float --batch).
foreach(m ur3 report_rrr puma3_simplified)
  gendyn_add_model(bench_${m}_float ${models_dir}/${m}.yaml NAME ${m}_float PRECISION float BATCH)
  gendyn_bench_flags(bench_${m}_float)
endforeach()
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE benchmark::benchmark bench_report_rrr_final bench_puma3_simplified_final bench_ur3_final
  bench_report_rrr_float bench_puma3_simplified_float bench_ur3_float)
target_include_directories(bench_batch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_batch PRIVATE GENDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gendyn_bench_flags(bench_batch)

add_executable(loop_jitter loop_jitter.cpp)
target_link_libraries(loop_jitter PRIVATE gendyn::runtime)
gendyn_bench_flags(loop_jitter)

# Smoke tests: prove each program runs (and that its built-in agreement checks pass); the figures
# of such a short run mean nothing. `ctest -L bench`.
if(BUILD_TESTING OR GENDYN_BUILD_TESTS)
  add_test(NAME bench_kernels_smoke COMMAND bench_kernels --benchmark_min_time=0.01)
  add_test(NAME bench_simulation_smoke COMMAND bench_simulation --benchmark_min_time=0.01)
  add_test(NAME bench_loop_smoke COMMAND bench_loop --benchmark_min_time=0.01)
  add_test(NAME bench_derived_smoke COMMAND bench_derived --benchmark_min_time=0.01)
  add_test(NAME bench_batch_smoke COMMAND bench_batch --benchmark_min_time=0.01)
  # 0.2 s of the real loop; it only has to run all its cycles (the exit status never depends on
  # the timing). setup_realtime() is attempted; without the privileges it only warns.
  add_test(NAME loop_jitter_smoke COMMAND loop_jitter --seconds 0.2)
  set_tests_properties(bench_kernels_smoke bench_simulation_smoke bench_loop_smoke bench_derived_smoke bench_batch_smoke loop_jitter_smoke
                       PROPERTIES LABELS bench TIMEOUT 120)
endif()

# bench_peers: gendyn's final kernels against KDL, MuJoCo and the numeric RNE, on ur3 and on its
# first three joints (ur3_3dof.yaml); see bench/README.md. Built only when both libraries are
# found. Both are found directly (Debian 12's mujocoConfig.cmake is broken).
find_library(KDL_LIBRARY orocos-kdl)
find_path(KDL_INCLUDE_DIR kdl/chain.hpp)
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(KDL_LIBRARY AND KDL_INCLUDE_DIR AND MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
  gendyn_add_model(bench_ur3_3dof_final ${CMAKE_CURRENT_SOURCE_DIR}/ur3_3dof.yaml NAME ur3_3dof_final)
  gendyn_bench_flags(bench_ur3_3dof_final)

  # KDL glue: always baseline x86-64, even with GENDYN_BENCH_NATIVE. Debian's liborocos-kdl is an
  # SSE2 build; glue compiled with -march=native crashes freeing KDL's Eigen members. -march=x86-64
  # comes last and so also overrides a -march=native in CMAKE_CXX_FLAGS.
  set(peers_kdl_flags ${bench_flags})
  list(REMOVE_ITEM peers_kdl_flags -march=native)
  add_library(gendyn_bench_peers_kdl STATIC peers_kdl.cpp)
  target_include_directories(gendyn_bench_peers_kdl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             PRIVATE ${KDL_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(gendyn_bench_peers_kdl PUBLIC gendyn::core PRIVATE ${KDL_LIBRARY} Eigen3::Eigen)
  gendyn_warnings(gendyn_bench_peers_kdl)
  target_compile_options(gendyn_bench_peers_kdl PRIVATE ${peers_kdl_flags} -march=x86-64)

  add_library(gendyn_bench_peers_mujoco STATIC peers_mujoco.cpp)
  target_include_directories(gendyn_bench_peers_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                             PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(gendyn_bench_peers_mujoco PUBLIC gendyn::core PRIVATE ${MUJOCO_LIBRARY})
  gendyn_bench_flags(gendyn_bench_peers_mujoco)

  add_executable(bench_peers bench_peers.cpp)
  target_link_libraries(bench_peers PRIVATE benchmark::benchmark gendyn::runtime gendyn_bench_rne
    gendyn_bench_peers_kdl gendyn_bench_peers_mujoco bench_ur3_final bench_ur3_3dof_final)
  target_include_directories(bench_peers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bench_peers PRIVATE
    GENDYN_BENCH_UR3_YAML="${models_dir}/ur3.yaml"
    GENDYN_BENCH_UR3_3DOF_YAML="${CMAKE_CURRENT_SOURCE_DIR}/ur3_3dof.yaml")
  gendyn_bench_flags(bench_peers)

  # The floating-base quadruped and humanoid (TALOS, 30 joints; bench/humanoid/) against the numeric
  # tree baseline and MuJoCo's free joint (KDL's trees have no floating base).
  gendyn_add_model(bench_solo12_final ${models_dir}/solo12.yaml NAME solo12_final)
  gendyn_bench_flags(bench_solo12_final)
  gendyn_add_model(bench_humanoid_final ${CMAKE_CURRENT_SOURCE_DIR}/humanoid/humanoid.yaml NAME humanoid_final)
  gendyn_bench_flags(bench_humanoid_final)
  add_executable(bench_floating bench_floating.cpp)
  target_link_libraries(bench_floating PRIVATE benchmark::benchmark gendyn_bench_rne_tree bench_solo12_final bench_humanoid_final
                        Eigen3::Eigen ${MUJOCO_LIBRARY})
  target_include_directories(bench_floating PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests ${MUJOCO_INCLUDE_DIR})
  target_compile_definitions(bench_floating PRIVATE GENDYN_BENCH_SOLO12_URDF="${models_dir}/urdf/solo12.urdf"
                             GENDYN_BENCH_HUMANOID_URDF="${CMAKE_CURRENT_SOURCE_DIR}/humanoid/humanoid.urdf"
                             GENDYN_BENCH_SOLO12_YAML="${models_dir}/solo12.yaml"
                             GENDYN_BENCH_HUMANOID_YAML="${CMAKE_CURRENT_SOURCE_DIR}/humanoid/humanoid.yaml")
  gendyn_bench_flags(bench_floating)

  # The same kernels at eight layouts: one object of placement.cpp, linked with fillers of other
  # sizes before it and between the kernel libraries each time (bench/placement.sh runs them and
  # gives medians). Filler sizes: multiples of 16 below 4 KiB, spread over the page.
  add_library(bench_placement_main OBJECT placement.cpp)
  target_link_libraries(bench_placement_main PRIVATE gendyn_bench_rne_tree bench_solo12_final bench_humanoid_final Eigen3::Eigen)
  target_include_directories(bench_placement_main PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bench_placement_main PRIVATE GENDYN_BENCH_SOLO12_URDF="${models_dir}/urdf/solo12.urdf"
                             GENDYN_BENCH_HUMANOID_URDF="${CMAKE_CURRENT_SOURCE_DIR}/humanoid/humanoid.urdf"
                             GENDYN_BENCH_SOLO12_YAML="${models_dir}/solo12.yaml"
                             GENDYN_BENCH_HUMANOID_YAML="${CMAKE_CURRENT_SOURCE_DIR}/humanoid/humanoid.yaml")
  gendyn_bench_flags(bench_placement_main)
  foreach(k RANGE 7)
    foreach(slot a b c)
      if(slot STREQUAL "a")
        math(EXPR bytes "(${k} * 1328) % 4096")
      elseif(slot STREQUAL "b")
        math(EXPR bytes "(${k} * 2896 + 400) % 4096")
      else()
        math(EXPR bytes "(${k} * 656 + 1200) % 4096")
      endif()
      # A static library each: the linker places archive members in the order it takes them,
      # and placement.cpp refers to every filler, so each is taken where it stands in the line.
      add_library(bench_placement_filler_${k}${slot} STATIC placement_filler.cpp)
      target_compile_definitions(bench_placement_filler_${k}${slot} PRIVATE GENDYN_PLACEMENT_FILLER=${bytes}
                                 GENDYN_PLACEMENT_NAME=gendyn_placement_filler_${slot})
    endforeach()
    add_executable(bench_placement_${k} $<TARGET_OBJECTS:bench_placement_main>)
    target_link_libraries(bench_placement_${k} PRIVATE bench_placement_filler_${k}a gendyn_bench_rne_tree
                          bench_placement_filler_${k}b bench_solo12_final bench_placement_filler_${k}c bench_humanoid_final
                          Eigen3::Eigen)
  endforeach()

  # The dual-arm torso (a fixed-base tree of 13 joints) against the numeric tree baseline, KDL's tree
  # solver and MuJoCo, on its URDF (read by urdfdom for KDL). The program includes KDL: baseline
  # x86-64, as the glue.
  find_library(GENDYN_BENCH_URDFDOM_LIBRARY urdfdom_model)
  find_path(GENDYN_BENCH_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h)
  if(GENDYN_BENCH_URDFDOM_LIBRARY AND GENDYN_BENCH_URDFDOM_INCLUDE_DIR)
    gendyn_add_model(bench_dual_ur3_final ${models_dir}/dual_ur3.yaml NAME dual_ur3_final)
    gendyn_bench_flags(bench_dual_ur3_final)
    add_executable(bench_tree bench_tree.cpp)
    target_link_libraries(bench_tree PRIVATE benchmark::benchmark gendyn_bench_rne_tree bench_dual_ur3_final Eigen3::Eigen ${KDL_LIBRARY}
                          ${MUJOCO_LIBRARY} ${GENDYN_BENCH_URDFDOM_LIBRARY})
    target_include_directories(bench_tree PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${KDL_INCLUDE_DIR} ${MUJOCO_INCLUDE_DIR}
                               ${GENDYN_BENCH_URDFDOM_INCLUDE_DIR})
    target_compile_definitions(bench_tree PRIVATE GENDYN_BENCH_DUAL_UR3_URDF="${models_dir}/urdf/dual_ur3.urdf"
                               GENDYN_BENCH_DUAL_UR3_YAML="${models_dir}/dual_ur3.yaml")
    target_compile_options(bench_tree PRIVATE ${peers_kdl_flags} -march=x86-64)
  endif()

  if(BUILD_TESTING OR GENDYN_BUILD_TESTS)
    add_test(NAME bench_peers_smoke COMMAND bench_peers --benchmark_min_time=0.01)
    add_test(NAME bench_floating_smoke COMMAND bench_floating --benchmark_min_time=0.01)
    set_tests_properties(bench_peers_smoke bench_floating_smoke PROPERTIES LABELS bench TIMEOUT 120)
    if(TARGET bench_tree)
      add_test(NAME bench_tree_smoke COMMAND bench_tree --benchmark_min_time=0.01)
      set_tests_properties(bench_tree_smoke PROPERTIES LABELS bench TIMEOUT 120)
    endif()
  endif()
else()
  message(STATUS "bench_peers not built: needs KDL (liborocos-kdl-dev) and MuJoCo (libmujoco-dev)")
endif()
