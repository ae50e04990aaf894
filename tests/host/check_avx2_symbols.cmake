# check_avx2_symbols.cmake - the AVX2 unit of the planner (planner_simulation_avx2.cpp)
# may only give AVX2 code to functions that nothing else calls.
#
# A weak (inline or template) function compiled in that unit has the same name as the
# baseline units' copy, and the linker keeps one of them: an AVX2 copy would then run
# on processors without AVX2. So every function of OBJECT with an instruction that
# target("avx2") allows and the baseline does not (any VEX-encoded one, v-prefixed, on
# xmm or ymm registers; popcnt) must be local to the object (the unit's unnamed
# namespace) or a kernel-tagged instance (PlanProblem::run<..., 1> and
# constraints_n<..., 1>, with their lambdas), and at least one must (else the unit is
# not compiled for AVX2). -O3 gives ymm code, -O2 and -O0 VEX xmm code only.
#
#   cmake -DOBJDUMP=objdump -DNM=nm -DOBJECT=planner_simulation_avx2.cpp.o -P check_avx2_symbols.cmake
foreach(v OBJDUMP NM OBJECT)
  if(NOT ${v})
    message(FATAL_ERROR "check_avx2_symbols: ${v} not given")
  endif()
endforeach()
if(NOT EXISTS "${OBJECT}")
  message(FATAL_ERROR "check_avx2_symbols: ${OBJECT} does not exist")
endif()

# Global and weak text symbols of the object (mangled).
execute_process(COMMAND "${NM}" --defined-only "${OBJECT}" OUTPUT_VARIABLE nm_out RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "check_avx2_symbols: ${NM} failed")
endif()
string(REPLACE "\n" ";" nm_lines "${nm_out}")
set(global)
foreach(line IN LISTS nm_lines)
  if(line MATCHES "^[0-9a-f]+ [TWVu] (.+)$")
    list(APPEND global "${CMAKE_MATCH_1}")
  endif()
endforeach()

# Functions with an AVX2-target instruction (mangled names; objdump labels "<name>:").
execute_process(COMMAND "${OBJDUMP}" -d --no-show-raw-insn "${OBJECT}" OUTPUT_VARIABLE dis RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "check_avx2_symbols: ${OBJDUMP} failed")
endif()
string(REPLACE ";" "," dis "${dis}")  # no list separators inside instructions
string(REPLACE "\n\n" ";" blocks "${dis}")  # objdump separates functions by a blank line
set(avx_functions)
foreach(block IN LISTS blocks)
  if(block MATCHES "\n *[0-9a-f]+:\t(v[a-z0-9]+|popcnt)[ \n]" AND block MATCHES "(^|\n)[0-9a-f]+ <([^>\n]+)>:\n")
    list(APPEND avx_functions "${CMAKE_MATCH_2}")
  endif()
endforeach()
list(REMOVE_DUPLICATES avx_functions)
list(LENGTH avx_functions n_avx)
if(n_avx EQUAL 0)
  message(FATAL_ERROR "check_avx2_symbols: no function of ${OBJECT} has a VEX (AVX) instruction")
endif()

# A global AVX2 function must carry the kernel tag: PlanProblem::run<S, 1> mangles as
# ..._ZNK5slosh7planner11PlanProblem3runI<S>Li1EEEv... and constraints_n<N, 1> as
# ...constraints_nILi<N>ELi1EEEv...; their lambdas start with the same prefix.
set(bad)
set(n_global 0)
foreach(f IN LISTS avx_functions)
  list(FIND global "${f}" at)
  if(at LESS 0)
    continue()
  endif()
  math(EXPR n_global "${n_global} + 1")
  if(NOT f MATCHES "^_ZZ?NK5slosh7planner11PlanProblem(3runI.*Li1EEEv|13constraints_nILi[0-9]+ELi1EEEv)")
    list(APPEND bad "${f}")
  endif()
endforeach()
if(bad)
  string(REPLACE ";" "\n  " bad_text "${bad}")
  message(FATAL_ERROR "check_avx2_symbols: global functions with AVX2-target instructions that are not kernel-tagged "
                      "(the baseline code could call them):\n  ${bad_text}")
endif()
message(STATUS "check_avx2_symbols: ${n_avx} functions have AVX2-target instructions, ${n_global} of them global, all kernel-tagged")
