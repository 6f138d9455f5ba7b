# Every batched block of a model (NS::batch::block::KERNEL) in a program or library (FILE) must do
# its double arithmetic (TYPE pd, the default; ps for float kernels) on packed vectors of REG
# registers (xmm, ymm, zmm): at least 95% of the
# additions, subtractions, multiplications, divisions and fused multiply-adds of every block that
# has any packed (the rest: square roots lane by lane in inverse kinematics).
# cmake -DOBJDUMP=... -DFILE=... -DNS=ur3 -DREG=xmm [-DTYPE=ps] -P check_batch_packed.cmake
if(NOT TYPE)
  set(TYPE pd)
endif()
string(REPLACE "p" "s" scalar_type "${TYPE}")  # pd -> sd, ps -> ss
execute_process(COMMAND ${OBJDUMP} -d -C --no-show-raw-insn ${FILE} OUTPUT_VARIABLE dis RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${FILE}")
endif()
# One list element per function (objdump ends each with a blank line); a regular expression over
# the whole text would recurse too deep for CMake on a large model.
string(REPLACE ";" "," dis "${dis}")
string(REPLACE "\n\n" ";" functions "${dis}")
set(blocks "")
foreach(f ${functions})
  string(FIND "${f}" "<${NS}::batch::block::" at)
  if(at GREATER_EQUAL 0 AND at LESS 40)
    list(APPEND blocks "${f}")
  endif()
endforeach()
list(LENGTH blocks count)
if(count EQUAL 0)
  message(FATAL_ERROR "no ${NS}::batch::block:: functions in ${FILE}")
endif()
set(bad "")
foreach(body ${blocks})
  string(REGEX MATCH "block::[a-z_]+" name "${body}")
  string(REGEX MATCHALL "v?(add|sub|mul|div)${TYPE}[^\n]*%${REG}|vfn?m(add|sub)[0-9]+${TYPE}[^\n]*%${REG}" packed "${body}")
  string(REGEX MATCHALL "[ \t]v?(add|sub|mul|div)${scalar_type}[ \t]|vfn?m(add|sub)[0-9]+${scalar_type}" scalar "${body}")
  list(LENGTH packed p)
  list(LENGTH scalar s)
  math(EXPR total "${p} + ${s}")
  message(STATUS "${NS}::batch::${name}: ${p} packed on ${REG}, ${s} scalar")
  if(total EQUAL 0)
    # A kernel without arithmetic (a constant mass matrix, no gravity): nothing to pack.
  elseif(p EQUAL 0)
    list(APPEND bad "${name}: no packed arithmetic on ${REG}")
  else()
    math(EXPR share "100 * ${p} / ${total}")
    if(share LESS 95)
      list(APPEND bad "${name}: only ${share}% of its arithmetic packed")
    endif()
  endif()
endforeach()
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "${FILE}: batched blocks not vectorised:\n  ${bad}")
endif()
message(STATUS "${count} batched blocks of ${NS}, all packed on ${REG}")
