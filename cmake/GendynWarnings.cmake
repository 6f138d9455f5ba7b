# gendyn_warnings(<target>): the project's warning set (clean builds are required).
function(gendyn_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()
# GCC 12 reports a false -Wrestrict inside libstdc++'s operator+(const char*, std::string&&)
# (GCC PR 105651, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
