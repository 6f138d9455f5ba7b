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
  gendyn_add_model(gendyn_model_${name} ${yaml} NAME ${name})
  gendyn_warnings(gendyn_model_${name})
  list(APPEND model_libs gendyn_model_${name})
  string(APPEND table_includes "#include \"${name}.hpp\"\n")
  string(APPEND table_entries "      make_table(\"${name}\", \"${yaml}\", ${name}::kDof, Tag_${name}{}),\n")
  string(APPEND table_tags "GENDYN_TABLE_TAG(${name})\n")
endforeach()
configure_file(support/model_tables.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/model_tables.cpp @ONLY)

add_executable(gendyn_tests
  main.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/model_tables.cpp
  reference/numeric_rnea.cpp
  test_model_load.cpp
  test_expr.cpp
  test_passes.cpp
  test_emit.cpp
  test_sin_cos.cpp
  test_options.cpp
  test_op_count_pins.cpp
  test_reference_self.cpp
  test_kernels_vs_reference.cpp
  test_physics.cpp
  seeds/test_report.cpp
  seeds/test_scara_ts80.cpp
  seeds/test_puma3_simplified.cpp
  seeds/test_crs_arm.cpp
  seeds/test_ur3.cpp)
target_include_directories(gendyn_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gendyn_tests PRIVATE gendyn::core Catch2::Catch2 Eigen3::Eigen ${model_libs})
target_compile_definitions(gendyn_tests PRIVATE
  GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  GENDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GENDYN_EXE="$<TARGET_FILE:gendyn>")
gendyn_warnings(gendyn_tests)
catch_discover_tests(gendyn_tests)

# generated/ must be what the generator produces now.
add_test(NAME generated_is_current
         COMMAND ${CMAKE_COMMAND} -DGENDYN=$<TARGET_FILE:gendyn> -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/generated_check -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)

# The installed package works for a consumer project (find_package + gendyn_add_model).
add_test(NAME consumer_project
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_check -DMODEL=${PROJECT_SOURCE_DIR}/models/report_rrr.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS "package" TIMEOUT 600)

# Runtime tests: one executable over tests/runtime/*.cpp, linked with the generated models.
file(GLOB runtime_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
if(runtime_test_sources)
  add_executable(runtime_tests main.cpp reference/numeric_rnea.cpp ${runtime_test_sources})
  target_include_directories(runtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(runtime_tests PRIVATE gendyn::runtime gendyn::core Catch2::Catch2 Eigen3::Eigen ${model_libs})
  target_compile_definitions(runtime_tests PRIVATE GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  gendyn_warnings(runtime_tests)
  catch_discover_tests(runtime_tests TEST_PREFIX "runtime: ")
endif()

# The Comedi backend's tests (tests/runtime/test_comedi.cpp) only where gendyn::runtime_comedi is built.
if(TARGET runtime_tests)
  if(TARGET gendyn_runtime_comedi)
    target_link_libraries(runtime_tests PRIVATE gendyn::runtime_comedi)
  else()
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/runtime/test_comedi.cpp PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endif()
