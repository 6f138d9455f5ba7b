# The six-angle sin_cos() of a trig_simd_check program (EXE), whether inlined into its probe
# function or called from it, must do its arithmetic on packed vectors of REG registers (xmm, ymm,
# zmm): at least MIN packed multiplies or fused multiply-adds.
# cmake -DOBJDUMP=... -DEXE=... -DREG=ymm -DMIN=10 -P check_packed.cmake
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${EXE} OUTPUT_VARIABLE dis RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${EXE}")
endif()
# A function's disassembly: from its label to the blank line that ends it.
function(section label out)
  string(REGEX MATCH "<${label}>:\n[^\n]*(\n[^\n]+)*" body "${dis}")
  set(${out} "${body}" PARENT_SCOPE)
endfunction()
section("gendyn_trig_probe" probe)
if(probe STREQUAL "")
  message(FATAL_ERROR "no gendyn_trig_probe in ${EXE}")
endif()
section("_ZN3ur37sin_cosILm6E[^>]*" called)  # ur3::sin_cos<6>, if not inlined
string(REGEX MATCHALL "(v?mulpd|vfn?m(add|sub)[0-9]+pd)[^\n]*%${REG}" packed "${probe}\n${called}")
list(LENGTH packed n)
message(STATUS "six-angle sin_cos: ${n} packed multiplies / FMAs on ${REG}")
if(n LESS ${MIN})
  message(FATAL_ERROR "the six-angle sin_cos has ${n} packed multiplies / FMAs on ${REG}, expected at least ${MIN}")
endif()
