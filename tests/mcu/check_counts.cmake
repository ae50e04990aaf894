# Runs a bench image under QEMU (-icount shift=0, deterministic) and checks the
# instruction counts it prints against reference values within a band.
#   cmake -DQEMU=<qemu-system-arm> -DELF=<image> -DHEADER=<regex a line must start with>
#         -DBAND_PERCENT=<band> -DEXPECT="<label>=<count>|<label>=<count>|..." -P check_counts.cmake
# <label> is the text before ": N instructions per call" (a mean) or ": N
# instructions (call K)" (a worst single call, "<part> worst") in the image's output.
# Every count is printed with its reference; any count outside
# reference * (1 +- BAND_PERCENT/100), widened to at least +-40 instructions,
# a missing label, a calibration other than 1000 or a non-zero exit fails the
# test. QEMU is killed after 120 s. The 40: the image reads SysTick, one count
# per 40 instructions, so a part whose loop costs close to a multiple of 40
# can read one count high or low on every call depending on where the code
# and its start phase land (seen: CORDIC atan2 560 or 600 after an unrelated
# change elsewhere in the image).
foreach(v QEMU ELF HEADER BAND_PERCENT EXPECT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_counts.cmake: -D${v}=... is required")
  endif()
endforeach()
execute_process(
  COMMAND ${QEMU} -M mps2-an386 -nographic -monitor none -semihosting-config enable=on,target=native
          -icount shift=0,sleep=off -kernel ${ELF}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 120)
set(out "${out}${err}")  # semihosting output may come on either stream
message("${out}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "QEMU run of ${ELF} ended with '${rc}'")
endif()
if(NOT out MATCHES "(^|\n)${HEADER}")
  message(FATAL_ERROR "no output line starts with the expected header '${HEADER}'")
endif()
if(NOT out MATCHES "calibration \\(1000 nops\\): 1000 instructions per call")
  message(FATAL_ERROR "calibration is not 1000 instructions for 1000 NOPs: counts cannot be trusted")
endif()
string(REPLACE "\n" ";" lines "${out}")
string(REPLACE "|" ";" pairs "${EXPECT}")
set(failed 0)
foreach(pair IN LISTS pairs)
  string(FIND "${pair}" "=" eq REVERSE)
  string(SUBSTRING "${pair}" 0 ${eq} label)
  math(EXPR from "${eq} + 1")
  string(SUBSTRING "${pair}" ${from} -1 ref)
  set(found "")
  foreach(line IN LISTS lines)
    string(LENGTH "${label}: " n)
    string(SUBSTRING "${line}" 0 ${n} head)
    if(head STREQUAL "${label}: " AND line MATCHES "^.*: ([0-9]+) instructions( per call| \\(call [0-9]+\\))")
      set(found ${CMAKE_MATCH_1})
    endif()
  endforeach()
  if(found STREQUAL "")
    message("MISSING  ${label}: no count printed")
    set(failed 1)
    continue()
  endif()
  # Integer band: |found - ref| * 100 <= ref * BAND_PERCENT.
  math(EXPR diff "${found} - ${ref}")
  if(diff LESS 0)
    math(EXPR diff "-${diff}")
  endif()
  math(EXPR lhs "${diff} * 100")
  math(EXPR rhs "${ref} * ${BAND_PERCENT}")
  if(rhs LESS 4000)
    set(rhs 4000)  # one SysTick count: 40 instructions
  endif()
  math(EXPR lo "${ref} - ${rhs} / 100")
  math(EXPR hi "${ref} + ${rhs} / 100")
  if(lhs GREATER rhs)
    message("OUTSIDE  ${label}: ${found} instructions, reference ${ref} +- ${BAND_PERCENT} % (${lo}..${hi})")
    set(failed 1)
  else()
    message("ok       ${label}: ${found} instructions, reference ${ref} +- ${BAND_PERCENT} % (${lo}..${hi})")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "instruction counts of ${ELF} outside their band: update the reference in firmware/mcu/CMakeLists.txt and the README only for an intended change")
endif()
