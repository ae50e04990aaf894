# Cortex-M4F images for QEMU's mps2-an386 machine, each built twice:
#   float (slosh_fw_f32, hard-float ABI)    slosh_controller.elf, slosh_pil.elf, slosh_bench.elf
#   fixed (slosh_fw_q31, soft-float ABI)    slosh_controller_q31.elf, slosh_pil_q31.elf, slosh_bench_q31.elf
# and, for comparison, slosh_bench_softfloat.elf: the float build with emulated float.
# controller: SysTick 1 kHz scenario; pil: lockstep ticks over semihosting FIFOs
# (host bridge: slosh pil); bench: instruction counts per tick and per part.
function(slosh_add_image name build)
  set(parts)
  if(name MATCHES "bench")
    set(parts bench_parts_${build}.c)
  endif()
  set(main ${name}_main.c)
  set(target slosh_${name})
  set(src_build ${build})
  if(build STREQUAL "q31")
    set(target slosh_${name}_q31)
  elseif(build STREQUAL "softfloat")
    set(target slosh_${name}_softfloat)
    set(src_build float)
    set(parts bench_parts_float.c)
  endif()
  set(data)
  if(src_build STREQUAL "float")
    set(data ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_scenario_f32.c)
  endif()
  if(name STREQUAL "pil")
    # The built-in planned law (slosh law --builtin), in the PIL images only.
    set(law_data f32)
    if(src_build STREQUAL "q31")
      set(law_data q31)
    endif()
    list(APPEND parts scenario_law_${src_build}.c ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_builtin_law_${law_data}.c)
  endif()
  add_executable(${target} startup_mps2_an386.c semihosting.c ${main} scenario_${src_build}.c ${data} ${parts})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  if(build STREQUAL "q31")
    target_link_libraries(${target} PRIVATE slosh_fw_scenario_q31)
    target_compile_definitions(${target} PRIVATE SLOSH_TICK_FIXED=1)
  elseif(build STREQUAL "softfloat")
    target_link_libraries(${target} PRIVATE slosh_fw_f32_soft)
    target_compile_definitions(${target} PRIVATE SLOSH_BENCH_SOFT_FLOAT=1)
  else()
    target_link_libraries(${target} PRIVATE slosh_fw_f32)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wdouble-promotion)
  target_link_options(${target} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
    -Wl,-Map=${CMAKE_BINARY_DIR}/${target}.map)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
endfunction()

foreach(build float q31)
  foreach(image controller pil bench)
    slosh_add_image(${image} ${build})
  endforeach()
endforeach()
# For comparison: the float tick with every float operation emulated (an FPU-less core).
slosh_add_image(bench softfloat)
add_custom_command(TARGET slosh_controller POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:slosh_controller> VERBATIM)
add_custom_command(TARGET slosh_controller_q31 POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:slosh_controller_q31> VERBATIM)

# Image checks (run on the host by CTest), for every image: no heap, no stdio,
# size budget. The fixed-point images must also hold no floating-point
# instruction or call.
foreach(image controller pil bench)
  add_test(NAME ${image}_image_check
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh $<TARGET_FILE:slosh_${image}>)
  add_test(NAME ${image}_q31_image_check
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh --no-float $<TARGET_FILE:slosh_${image}_q31>)
endforeach()
# The emulated-float bench is a cost comparison, not a deployable image: with the
# calibrated estimator (the tick's default) its soft-float code is 67 KB, so its
# flash budget is 96 KiB (the deployable images keep 64 KiB).
add_test(NAME bench_softfloat_image_check
  COMMAND ${CMAKE_COMMAND} -E env TEXT_DATA_BUDGET=98304
          ${CMAKE_SOURCE_DIR}/scripts/check_image.sh $<TARGET_FILE:slosh_bench_softfloat>)
# ... and the check must notice one (the float image).
add_test(NAME no_float_check_rejects_float_image
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh --no-float $<TARGET_FILE:slosh_controller>)
set_tests_properties(no_float_check_rejects_float_image PROPERTIES WILL_FAIL TRUE)

# The check must reject an image that uses the heap and stdio.
add_executable(heap_probe EXCLUDE_FROM_ALL startup_mps2_an386.c ${CMAKE_SOURCE_DIR}/tests/mcu/heap_probe_main.c)
set_target_properties(heap_probe PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(heap_probe PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld --specs=nosys.specs)
add_test(NAME build_heap_probe COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target heap_probe)
set_tests_properties(build_heap_probe PROPERTIES FIXTURES_SETUP heap_probe)
add_test(NAME controller_image_check_rejects_heap
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh ${CMAKE_BINARY_DIR}/heap_probe.elf)
set_tests_properties(controller_image_check_rejects_heap PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED heap_probe)

# Smoke run under QEMU: boots, runs the built-in scenario at 1 kHz SysTick,
# exits through semihosting with 0 on success. -icount makes it deterministic,
# so the tick count and the peak heights (the README's figures) are matched exactly.
find_program(QEMU_SYSTEM_ARM qemu-system-arm)
option(SLOSH_ALLOW_NO_QEMU "Configure without qemu-system-arm (a warning; the QEMU and PIL tests are then not registered)" OFF)
set(slosh_have_qemu FALSE)
if(QEMU_SYSTEM_ARM AND EXISTS "${QEMU_SYSTEM_ARM}")
  set(slosh_have_qemu TRUE)
elseif(SLOSH_ALLOW_NO_QEMU)
  message(WARNING "\n*** qemu-system-arm not found (QEMU_SYSTEM_ARM='${QEMU_SYSTEM_ARM}'): the QEMU smoke runs, "
                  "instruction-count guards and PIL tests are NOT registered and will NOT run "
                  "(SLOSH_ALLOW_NO_QEMU=ON). ***\n")
else()
  message(FATAL_ERROR "qemu-system-arm not found (QEMU_SYSTEM_ARM='${QEMU_SYSTEM_ARM}'): the QEMU smoke runs, "
                      "instruction-count guards and PIL tests need it. Install it (scripts/setup.sh), pass "
                      "-DQEMU_SYSTEM_ARM=/path/to/qemu-system-arm, or configure with -DSLOSH_ALLOW_NO_QEMU=ON to "
                      "build the images without those tests.")
endif()
# One deterministic QEMU run of an image, passing when its output matches `pattern`.
function(slosh_qemu_test name image pattern)
  add_test(NAME ${name}
    COMMAND ${QEMU_SYSTEM_ARM} -M mps2-an386 -nographic -monitor none
            -semihosting-config enable=on,target=native -icount shift=0,sleep=off
            -kernel $<TARGET_FILE:${image}>)
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "${pattern}")
endfunction()
# Instruction counts of a bench image, each within SLOSH_COUNT_BAND_PERCENT of
# the value measured when the reference was set (the README's table). The
# counts are deterministic under -icount; the band lets small intended changes
# through and catches regressions. "label=count|label=count|...".
set(SLOSH_COUNT_BAND_PERCENT 5)
function(slosh_count_test name image header counts)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DQEMU=${QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:${image}> "-DHEADER=${header}"
            -DBAND_PERCENT=${SLOSH_COUNT_BAND_PERCENT} "-DEXPECT=${counts}"
            -P ${CMAKE_SOURCE_DIR}/tests/mcu/check_counts.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 150)
endfunction()
if(slosh_have_qemu)
  slosh_qemu_test(controller_qemu_smoke slosh_controller "\\(float\\): ticks 1762, peak eta PMD \\[um\\] 1851, PEN-tan \\[um\\] 0, ok")
  slosh_qemu_test(controller_q31_qemu_smoke slosh_controller_q31 "\\(fixed\\): ticks 1762, peak eta PMD \\[um\\] 1851, PEN-tan \\[um\\] 0, ok")
  slosh_count_test(controller_instruction_counts slosh_bench "float build, Cortex-M4F"
    "full tick=5761|full tick worst=7720|(after the setpoint) full tick worst=6040|full tick, moves from rest started on the next tick worst=7240|(after the setpoint) full tick, moves from rest started on the next tick worst=6280|FIR planners (3 axes + rotation)=1528|tilt law with rates=717|PMD N=3 estimator (multirate tick with heights)=2120|PEN N=1 estimator (multirate tick with heights)=836|PMD N=3 estimator (exponential method with heights)=1810|PEN N=1 estimator (exponential method with heights)=890")
  slosh_count_test(controller_q31_instruction_counts slosh_bench_q31 "fixed build, Cortex-M4F"
    "full tick=16293|full tick worst=25880|(after the setpoint) full tick worst=17320|full tick, moves from rest started on the next tick worst=20960|(after the setpoint) full tick, moves from rest started on the next tick worst=20760|FIR planners (3 axes + rotation)=3116|tilt law with rates=4308|PMD N=3 estimator (multirate tick with heights)=5666|PEN N=1 estimator (multirate tick with heights)=2267|PMD mode acceleration (one evaluation)=765|PEN mode acceleration (one evaluation)=1349|primitive: exact 64-bit square root=137|primitive: CORDIC atan2=448|primitive: polynomial sin and cos=147|primitive: Newton reciprocal=68|primitive: 64-bit division (slosh_fx_div)=91")
  slosh_count_test(controller_softfloat_instruction_counts slosh_bench_softfloat "float build, emulated float"
    "full tick=68740|full tick worst=83160|(after the setpoint) full tick worst=83160|full tick, moves from rest started on the next tick worst=83160|FIR planners (3 axes + rotation)=9715|tilt law with rates=17643|PMD N=3 estimator (multirate tick with heights)=32421|PEN N=1 estimator (multirate tick with heights)=12017|PMD N=3 estimator (exponential method with heights)=29291|PEN N=1 estimator (exponential method with heights)=13603")
endif()

# Processor-in-the-loop runs (need the host tool, built by the host preset first):
# the float image against the double build within tolerances, the fixed image
# against the host fixed-point build bit for bit. The runs are lockstep and
# QEMU runs with -icount, so the firmware's link counters are exact.
if(slosh_have_qemu AND NOT SLOSH_HOST_TOOL)
  message(WARNING "SLOSH_HOST_TOOL is not set: the PIL tests are replaced by the failing placeholder pil_tests_not_registered")
  add_test(NAME pil_tests_not_registered
    COMMAND ${CMAKE_COMMAND} "-DMESSAGE=SLOSH_HOST_TOOL (the host build's slosh) was not set at configure time: the PIL tests were not registered"
            -P ${CMAKE_SOURCE_DIR}/tests/mcu/fail_with_message.cmake)
elseif(slosh_have_qemu)
  # Registered even when the tool is not built yet: CTest then reports the runs as failed, not absent.
  if(NOT EXISTS "${SLOSH_HOST_TOOL}")
    message(WARNING "SLOSH_HOST_TOOL '${SLOSH_HOST_TOOL}' does not exist yet: build the host preset before running the PIL tests")
  endif()
  set(zero "oversized=0 bad_type=0 truncated=0 repeated=0 out_of_order=0 gaps=0 rejected_setpoints=0")
  foreach(build float fixed)
    if(build STREQUAL "float")
      set(image $<TARGET_FILE:slosh_pil>)
      set(suffix "")
      set(verdict ": match")
    else()
      set(image $<TARGET_FILE:slosh_pil_q31>)
      set(suffix "_q31")
      set(verdict "0 of 2500 output frames differ.*bit-identical, match")
    endif()
    set(pil ${SLOSH_HOST_TOOL} pil --build ${build} --elf ${image} --qemu ${QEMU_SYSTEM_ARM})
    add_test(NAME pil${suffix}_line COMMAND ${pil} --scenario line)
    add_test(NAME pil${suffix}_stop_on_silent_host COMMAND ${pil} --scenario stop)
    add_test(NAME pil${suffix}_link_faults
      COMMAND ${pil} --corrupt-every 7 --repeat-every 11 --silence-from 500 --silence-ticks 150)
    set_tests_properties(pil${suffix}_line PROPERTIES
      PASS_REGULAR_EXPRESSION "ticks=2500 frames=2500 bad_crc=0 ${zero} timeouts=0 .*\n.*${verdict}")
    set_tests_properties(pil${suffix}_stop_on_silent_host PROPERTIES
      PASS_REGULAR_EXPRESSION "ticks=2500 frames=300 bad_crc=0 ${zero} timeouts=1 .*\n.*${verdict}")
    set_tests_properties(pil${suffix}_link_faults PROPERTIES
      PASS_REGULAR_EXPRESSION "ticks=2500 frames=1861 bad_crc=224 oversized=0 bad_type=56 truncated=56 repeated=153 out_of_order=0 gaps=276 rejected_setpoints=0 timeouts=1 .*\n.*${verdict}")
    # The built-in planned law: played along the plan within 1 um / 1 urad, to rest, the law flag on the host build's ticks.
    add_test(NAME pil${suffix}_law COMMAND ${pil} --scenario law)
    set_tests_properties(pil${suffix}_law PROPERTIES
      PASS_REGULAR_EXPRESSION "ticks=2500 frames=2500 bad_crc=0 ${zero} timeouts=0 law=played .*\n.*${verdict}\n.*law played from tick 1: .*, at rest at the end; against the plan.*: match")
    set_tests_properties(pil${suffix}_line pil${suffix}_stop_on_silent_host pil${suffix}_link_faults pil${suffix}_law PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# The HIL image (hil_main.c: UART0 link, SysTick pacing, watchdog), both builds: slosh_hil.elf, slosh_hil_q31.elf.
include(hil_images.cmake)
