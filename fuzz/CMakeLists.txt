# libFuzzer targets (GENDYN_FUZZ=ON, clang only; see fuzz/README.md). The top level has already
# added -fsanitize=fuzzer-no-link,address,undefined to everything, gendyn_core included.
set(fuzz_link_flags -fsanitize=fuzzer,address,undefined)
foreach(target model_yaml expr urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE gendyn::core)
  target_compile_definitions(fuzz_${target} PRIVATE GENDYN_FUZZ_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_link_options(fuzz_${target} PRIVATE ${fuzz_link_flags})
  gendyn_warnings(fuzz_${target})
endforeach()
