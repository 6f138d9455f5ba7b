find_package(Catch2 2 REQUIRED)
include(Catch)

# Every shipped model, generated at build time exactly as a user's build would do it.
file(GLOB model_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.yaml)
list(SORT model_files)
set(model_libs)
set(table_includes "")
set(table_entries "")
foreach(yaml ${model_files})
  get_filename_component(name ${yaml} NAME_WE)
  gendyn_add_model(gendyn_model_${name} ${yaml} NAME ${name} BATCH)
  gendyn_warnings(gendyn_model_${name})
  # The float kernels (tests/test_float.cpp): the core ones and forward dynamics, single-state and
  # batched; -Wdouble-promotion proves no double arithmetic is left in them.
  gendyn_add_model(gendyn_model_${name}_f ${yaml} NAME ${name}_f PRECISION float BATCH EXTRA_ARGS --kernels forward_dynamics)
  gendyn_warnings(gendyn_model_${name}_f)
  target_compile_options(gendyn_model_${name}_f PRIVATE -Wdouble-promotion -Wconversion -Werror)
  list(APPEND model_libs gendyn_model_${name} gendyn_model_${name}_f)
  string(APPEND table_includes "#include \"${name}.hpp\"\n#include \"${name}_f.hpp\"\n")
  string(APPEND table_entries "      make_table(\"${name}\", \"${yaml}\", ${name}::kDof, Tag_${name}{}),\n")
  string(APPEND table_tags "GENDYN_TABLE_TAG(${name})\n")
endforeach()
configure_file(support/model_tables.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/model_tables.cpp @ONLY)

# The generated code of every shipped model under the strictest warnings (-Wconversion, -Wshadow,
# -Werror) and under ASan + UBSan (float casts included), run at finite, NaN, ±Inf and huge inputs:
# the same generated files as the model libraries above, compiled once more for this program.
# The float kernels of three of them (a chain, the one with symbolic parameters, a tree on a planar
# base): the same emitter paths in float. All twelve would add 85 s of compiling under the
# sanitizers (Solo-12's float files alone 34 s), against 16 s for these.
set(sanitized_float_models ur3 report_rrr mobile_ur3)
set(sanitized_sources ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/main.cpp)
set(sanitized_calls "")
set(sanitized_includes "")
foreach(yaml ${model_files})
  get_filename_component(name ${yaml} NAME_WE)
  get_target_property(srcs gendyn_model_${name} SOURCES)
  foreach(src ${srcs})
    if(src MATCHES "\\.cpp$")
      list(APPEND sanitized_sources ${src})
    endif()
  endforeach()
  set(variants ${name})
  string(APPEND sanitized_includes "#include \"${name}.hpp\"\n")
  if(name IN_LIST sanitized_float_models)  # and its float kernels
    get_target_property(srcs gendyn_model_${name}_f SOURCES)
    foreach(src ${srcs})
      if(src MATCHES "\\.cpp$")
        list(APPEND sanitized_sources ${src})
      endif()
    endforeach()
    string(APPEND sanitized_includes "#include \"${name}_f.hpp\"\n")
    list(APPEND variants ${name}_f)
  endif()
  foreach(ns ${variants})
    if(ns STREQUAL name)
      set(real double)
    else()
      set(real float)
    endif()
    string(APPEND sanitized_calls "  bad += sanitize::exercise<${real}, ${ns}::Params>(\"${ns}\", ${ns}::kKernelTable);\n")
    string(APPEND sanitized_calls "  bad += sanitize::exercise_batch<${real}, ${ns}::Params>(\"${ns}\", ${ns}::kKernelTable, ${ns}::batch::kKernelTable, &${ns}::batch::padded);\n")
  endforeach()
endforeach()
configure_file(sanitize/models.inc.in ${CMAKE_CURRENT_BINARY_DIR}/sanitize_models.inc @ONLY)
add_executable(sanitized_kernels ${sanitized_sources})
foreach(yaml ${model_files})
  get_filename_component(name ${yaml} NAME_WE)
  add_dependencies(sanitized_kernels gendyn_model_${name} gendyn_model_${name}_f)  # the libraries own the generation rules
  target_include_directories(sanitized_kernels PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gendyn/${name} ${CMAKE_CURRENT_BINARY_DIR}/gendyn/${name}_f)
endforeach()
target_include_directories(sanitized_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(sanitized_kernels PRIVATE GENDYN_NO_EIGEN)
set(sanitize_flags -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_compile_options(sanitized_kernels PRIVATE -O1 -g -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror ${sanitize_flags})
target_link_options(sanitized_kernels PRIVATE ${sanitize_flags})
add_test(NAME sanitized_kernels COMMAND sanitized_kernels)
set_tests_properties(sanitized_kernels PROPERTIES LABELS sanitize ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")

add_executable(gendyn_tests
  main.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/model_tables.cpp
  reference/numeric_rnea.cpp
  reference/numeric_tree.cpp
  test_model_load.cpp
  test_expr.cpp
  test_passes.cpp
  test_emit.cpp
  test_sin_cos.cpp
  test_batch.cpp
  test_float.cpp
  test_options.cpp
  test_op_count_pins.cpp
  test_reference_self.cpp
  test_kernels_vs_reference.cpp
  test_physics.cpp
  test_derived_kernels.cpp
  test_regressor.cpp
  test_urdf_input.cpp
  test_urdf_real.cpp
  test_urdf_tree.cpp
  test_couplings.cpp
  test_diagnostics.cpp
  test_trig_reduce.cpp
  test_fuzz_regressions.cpp
  test_algorithms.cpp
  test_registry.cpp
  test_tree_recursions.cpp
  test_tree_kernels.cpp
  test_yaml_tree.cpp
  test_floating_base.cpp
  test_tree_reference.cpp
  test_tree_regressor.cpp
  seeds/test_report.cpp
  seeds/test_scara_ts80.cpp
  seeds/test_puma3_simplified.cpp
  seeds/test_crs_arm.cpp
  seeds/test_ur3.cpp)
target_include_directories(gendyn_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/fuzz)
target_link_libraries(gendyn_tests PRIVATE gendyn::core Catch2::Catch2 Eigen3::Eigen ${model_libs})
target_compile_definitions(gendyn_tests PRIVATE
  GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  GENDYN_TEST_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/urdf"
  GENDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GENDYN_EXE="$<TARGET_FILE:gendyn>")
gendyn_warnings(gendyn_tests)
catch_discover_tests(gendyn_tests)

# The model header's vector sin_cos() built for each x86-64 instruction set (tests/simd/): lanes
# and accuracy against the C library (exit 77, skipped, where the CPU lacks the set), and packed
# arithmetic in its code (objdump), so a compiler that stopped vectorising it would be caught.
find_program(GENDYN_OBJDUMP objdump)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND GENDYN_OBJDUMP)
  foreach(isa sse2 avx2 avx512)
    if(isa STREQUAL "sse2")
      set(isa_flags -march=x86-64)
      set(lanes 2)
      set(reg xmm)
    elseif(isa STREQUAL "avx2")
      set(isa_flags -march=x86-64-v3)
      set(lanes 4)
      set(reg ymm)
    else()
      set(isa_flags -march=x86-64-v4)
      set(lanes 8)
      set(reg zmm)
    endif()
    add_executable(trig_simd_${isa} simd/trig_simd_check.cpp)
    add_dependencies(trig_simd_${isa} gendyn_model_ur3)
    target_include_directories(trig_simd_${isa} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gendyn/ur3)
    target_compile_options(trig_simd_${isa} PRIVATE -O2 ${isa_flags})
    target_compile_definitions(trig_simd_${isa} PRIVATE GENDYN_EXPECT_LANES=${lanes})
    add_test(NAME trig_simd_${isa} COMMAND trig_simd_${isa})
    set_tests_properties(trig_simd_${isa} PROPERTIES SKIP_RETURN_CODE 77)
    add_test(NAME trig_simd_${isa}_packed
             COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${GENDYN_OBJDUMP} -DEXE=$<TARGET_FILE:trig_simd_${isa}> -DREG=${reg} -DMIN=20
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/simd/check_packed.cmake)
    # The batched kernels for the same set (simd/batch_simd_check.cpp): UR3's whole library again,
    # compiled for it, and its blocks' code packed on its registers; then UR3's float kernels
    # (ur3_f: the core kernels and forward dynamics) on twice the lanes.
    foreach(precision double float)
      if(precision STREQUAL "double")
        set(prog batch_simd_${isa})
        set(lib ur3)
        set(packed pd)
        set(extra "")
      else()
        set(prog batch_simd_float_${isa})
        set(lib ur3_f)
        set(packed ps)
        set(extra GENDYN_FLOAT)
      endif()
      add_executable(${prog} simd/batch_simd_check.cpp)
      get_target_property(generated gendyn_model_${lib} SOURCES)
      target_sources(${prog} PRIVATE ${generated})
      add_dependencies(${prog} gendyn_model_${lib})
      target_include_directories(${prog} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gendyn/${lib} ${CMAKE_CURRENT_SOURCE_DIR})
      target_compile_options(${prog} PRIVATE -O2 ${isa_flags})
      target_compile_definitions(${prog} PRIVATE GENDYN_EXPECT_LANES=${lanes} GENDYN_NO_EIGEN ${extra})
      add_test(NAME ${prog} COMMAND ${prog})
      set_tests_properties(${prog} PROPERTIES SKIP_RETURN_CODE 77)
      add_test(NAME ${prog}_packed
               COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${GENDYN_OBJDUMP} -DFILE=$<TARGET_FILE:${prog}> -DNS=${lib} -DREG=${reg}
                       -DTYPE=${packed} -P ${CMAKE_CURRENT_SOURCE_DIR}/simd/check_batch_packed.cmake)
    endforeach()
  endforeach()
endif()

# Every shipped model's batched blocks, in the library the tests link (this build's target: baseline
# x86-64 unless the build says otherwise), do their arithmetic on packed xmm vectors at least.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND GENDYN_OBJDUMP)
  foreach(yaml ${model_files})
    get_filename_component(name ${yaml} NAME_WE)
    foreach(lib ${name} ${name}_f)  # the double kernels (pd) and the float ones (ps)
      if(lib STREQUAL name)
        set(packed pd)
      else()
        set(packed ps)
      endif()
      add_test(NAME batch_packed_${lib}
               COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${GENDYN_OBJDUMP} -DFILE=$<TARGET_FILE:gendyn_model_${lib}> -DNS=${lib} -DREG=[xyz]mm
                       -DTYPE=${packed} -P ${CMAKE_CURRENT_SOURCE_DIR}/simd/check_batch_packed.cmake)
    endforeach()
  endforeach()
endif()

# generated/ must be what the generator produces now.
add_test(NAME generated_is_current
         COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/generated_check -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)

# The manifest gendyn_add_model() reads must be what the kernel registry says now.
add_test(NAME manifest_is_current
         COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_manifest.cmake)

# The installed package works for a consumer project (find_package + gendyn_add_model).
add_test(NAME consumer_project
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_check -DMODEL=${PROJECT_SOURCE_DIR}/models/report_rrr.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS "package" TIMEOUT 600)

# Generation-time bounds (issue 14): the raw stage and the IK search within their budgets, with
# notes; --time-passes. Its own small program (no generated model libraries).
# Also output that does not depend on memory addresses (issue 15): generate() twice in one process.
add_executable(generation_tests main.cpp reference/numeric_rnea.cpp test_generation_budget.cpp test_determinism.cpp)
target_include_directories(generation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(generation_tests PRIVATE gendyn::core Catch2::Catch2 Eigen3::Eigen)
target_compile_definitions(generation_tests PRIVATE
  GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  GENDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GENDYN_EXE="$<TARGET_FILE:gendyn>")
add_dependencies(generation_tests gendyn)
gendyn_warnings(generation_tests)
catch_discover_tests(generation_tests TEST_PREFIX "generation: ")
# Output that does not depend on memory addresses (issue 15): the CLI on every shipped model and
# test URDF under several address layouts (randomised twice, fixed in the legacy mmap layout).
add_test(NAME address_independence
         COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/address_check -P ${CMAKE_CURRENT_SOURCE_DIR}/check_address_independence.cmake)
set_tests_properties(address_independence PROPERTIES TIMEOUT 600)
# ... nor on the build: gendyn built with clang-14 (RelWithDebInfo, in tests/clang_gendyn/) writes
# the same bytes as this build's for every model. It builds gendyn once more (a few minutes on two
# cores; kept between runs), so it takes both of ctest's slots and is labelled long.
find_program(GENDYN_CLANGXX clang++-14)
if(GENDYN_CLANGXX)
  add_test(NAME clang_build_output
           COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${PROJECT_SOURCE_DIR} -DCLANGXX=${GENDYN_CLANGXX}
                   -DBIN=${CMAKE_CURRENT_BINARY_DIR}/clang_gendyn -DWORK=${CMAKE_CURRENT_BINARY_DIR}/clang_check -DJOBS=2
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_clang_build.cmake)
  set_tests_properties(clang_build_output PROPERTIES LABELS long TIMEOUT 1800 PROCESSORS 2)
else()
  message(STATUS "gendyn: clang++-14 not found, clang_build_output not run")
endif()
# Generation time and peak memory for general-geometry chains of 5 and 7 joints and ur3, recorded
# (bench/gen_time.sh; figures in bench/README.md), never asserted.
add_test(NAME generation_time COMMAND ${PROJECT_SOURCE_DIR}/bench/gen_time.sh $<TARGET_FILE:gendyn>)
set_tests_properties(generation_time PROPERTIES LABELS long TIMEOUT 900)
# The same with Ninja, whose depfile handling differs from make's; and through add_subdirectory(gendyn)
# (it builds gendyn again, so it is slow). run.cmake also checks that editing a URDF regenerates
# the models read from it, including a YAML model on it (through gendyn's depfile).
find_program(GENDYN_NINJA ninja)
if(GENDYN_NINJA)
  add_test(NAME consumer_project_ninja
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DGENERATOR=Ninja
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_check_ninja -DMODEL=${PROJECT_SOURCE_DIR}/models/report_rrr.yaml
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(consumer_project_ninja PROPERTIES LABELS "package" TIMEOUT 600)
endif()
add_test(NAME consumer_subdirectory
         COMMAND ${CMAKE_COMMAND} -DMODE=subdirectory -DGENDYN_SOURCE=${PROJECT_SOURCE_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_check_subdirectory -DMODEL=${PROJECT_SOURCE_DIR}/models/report_rrr.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_subdirectory PROPERTIES LABELS "package" TIMEOUT 1800)
# gendyn --depfile itself: the rule, its escaping, and no depfile from a failing run.
add_test(NAME consumer_depfile
         COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_depfile -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/depfile.cmake)
set_tests_properties(consumer_depfile PROPERTIES TIMEOUT 120)

# gendyn_add_python_module: the kernels from Python (pytest).
add_subdirectory(python)

# Runtime tests: one executable over tests/runtime/*.cpp, linked with the generated models.
file(GLOB runtime_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
if(runtime_test_sources)
  add_executable(runtime_tests main.cpp reference/numeric_rnea.cpp ${runtime_test_sources})
  target_include_directories(runtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(runtime_tests PRIVATE gendyn::runtime gendyn::core Catch2::Catch2 Eigen3::Eigen ${model_libs})
  target_compile_definitions(runtime_tests PRIVATE GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  gendyn_warnings(runtime_tests)
  catch_discover_tests(runtime_tests TEST_PREFIX "runtime: ")
  # The full soak of tests/runtime/test_faults.cpp (10^7 simulated cycles; hidden from the
  # discovered tests, which run its 10^5-cycle variant).
  add_test(NAME "runtime:soak 1e7" COMMAND runtime_tests "[.soak_long]")
  set_tests_properties("runtime:soak 1e7" PROPERTIES LABELS long TIMEOUT 900)
endif()

# The Comedi backend's tests (tests/runtime/test_comedi.cpp) only where gendyn::runtime_comedi is built.
if(TARGET runtime_tests)
  if(TARGET gendyn_runtime_comedi)
    target_link_libraries(runtime_tests PRIVATE gendyn::runtime_comedi)
  else()
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/runtime/test_comedi.cpp PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endif()

# Third-party oracles (tests/oracles/*.cpp): the generated kernels against Orocos KDL and MuJoCo
# (on the MJCF from gendyn::exporter), plus a URDF round trip through urdfdom when it is found.
# Built only when KDL and MuJoCo are installed. Debian 12's mujocoConfig.cmake is broken, so the
# libraries are found directly. KDL glue must not be built with -march=native (Debian's
# liborocos-kdl is baseline x86-64).
find_library(GENDYN_KDL_LIBRARY orocos-kdl)
find_path(GENDYN_KDL_INCLUDE_DIR kdl/chain.hpp)
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(GENDYN_URDFDOM_MODEL_LIBRARY urdfdom_model)
find_path(GENDYN_URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h)
if(GENDYN_KDL_LIBRARY AND GENDYN_KDL_INCLUDE_DIR AND MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
  set(oracle_sources
    main.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/model_tables.cpp
    reference/numeric_rnea.cpp
    oracles/test_kdl.cpp
    oracles/test_mujoco.cpp
    oracles/test_floating_base.cpp)
  if(GENDYN_URDFDOM_MODEL_LIBRARY AND GENDYN_URDFDOM_INCLUDE_DIR)
    list(APPEND oracle_sources oracles/test_urdf.cpp oracles/test_urdf_chains.cpp oracles/test_export_tree.cpp)
  else()
    message(STATUS "gendyn: urdfdom not found, oracle_tests without the URDF round trip")
  endif()
  add_executable(oracle_tests ${oracle_sources})
  target_include_directories(oracle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(oracle_tests SYSTEM PRIVATE ${GENDYN_KDL_INCLUDE_DIR} ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(oracle_tests PRIVATE gendyn::core Catch2::Catch2 Eigen3::Eigen ${model_libs}
                        ${GENDYN_KDL_LIBRARY} ${MUJOCO_LIBRARY})
  if(GENDYN_URDFDOM_MODEL_LIBRARY AND GENDYN_URDFDOM_INCLUDE_DIR)
    target_include_directories(oracle_tests SYSTEM PRIVATE ${GENDYN_URDFDOM_INCLUDE_DIR})
    target_link_libraries(oracle_tests PRIVATE ${GENDYN_URDFDOM_MODEL_LIBRARY})
  endif()
  target_compile_definitions(oracle_tests PRIVATE GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                             GENDYN_TEST_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/urdf")
  target_compile_options(oracle_tests PRIVATE -march=x86-64)
  gendyn_warnings(oracle_tests)
  catch_discover_tests(oracle_tests TEST_PREFIX "oracle: ")
else()
  message(STATUS "gendyn: Orocos KDL and/or MuJoCo not found, oracle_tests not built")
endif()
