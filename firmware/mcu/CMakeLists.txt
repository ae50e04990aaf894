# Cortex-M4F images for QEMU's mps2-an386 machine, each built twice:
#   float (slosh_core_f32, hard-float ABI)    slosh_controller.elf, slosh_pil.elf, slosh_bench.elf
#   fixed (slosh_core_q31, soft-float ABI)    slosh_controller_q31.elf, slosh_pil_q31.elf, slosh_bench_q31.elf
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
  add_executable(${target} startup_mps2_an386.c semihosting.c ${main} scenario_${src_build}.c ${parts})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  if(build STREQUAL "q31")
    target_link_libraries(${target} PRIVATE slosh_core_q31)
  elseif(build STREQUAL "softfloat")
    target_link_libraries(${target} PRIVATE slosh_core_f32_soft)
    target_compile_definitions(${target} PRIVATE SLOSH_BENCH_SOFT_FLOAT=1)
  else()
    target_link_libraries(${target} PRIVATE slosh_core_f32)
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

# Image checks (run on the host by CTest): no heap, no stdio, size budget.
add_test(NAME controller_image_check
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh $<TARGET_FILE:slosh_controller>)
# The fixed-point image must also hold no floating-point instruction or call.
add_test(NAME controller_q31_image_check
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh --no-float $<TARGET_FILE:slosh_controller_q31>)
add_test(NAME pil_q31_image_check
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh --no-float $<TARGET_FILE:slosh_pil_q31>)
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
# exits through semihosting with 0 on success. -icount makes it deterministic.
find_program(QEMU_SYSTEM_ARM qemu-system-arm)
# One deterministic QEMU run of an image, passing when its output matches `pattern`.
function(slosh_qemu_test name image pattern)
  add_test(NAME ${name}
    COMMAND ${QEMU_SYSTEM_ARM} -M mps2-an386 -nographic -monitor none
            -semihosting-config enable=on,target=native -icount shift=0,sleep=off
            -kernel $<TARGET_FILE:${image}>)
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "${pattern}")
endfunction()
if(QEMU_SYSTEM_ARM)
  slosh_qemu_test(controller_qemu_smoke slosh_controller "\\(float\\): ticks [0-9]+.*, ok")
  slosh_qemu_test(controller_q31_qemu_smoke slosh_controller_q31 "\\(fixed\\): ticks [0-9]+.*, ok")
  slosh_qemu_test(controller_instruction_counts slosh_bench "float build.*\n.*\nfull tick: [0-9]+ instructions")
  slosh_qemu_test(controller_q31_instruction_counts slosh_bench_q31 "fixed build.*\n.*\nfull tick: [0-9]+ instructions")
  slosh_qemu_test(controller_softfloat_instruction_counts slosh_bench_softfloat
    "emulated float.*\n.*\nfull tick: [0-9]+ instructions")
endif()

# Processor-in-the-loop runs (need the host tool, built by the host preset first):
# the float image against the double build within tolerances, the fixed image
# against the host fixed-point build bit for bit.
if(QEMU_SYSTEM_ARM AND EXISTS "${SLOSH_HOST_TOOL}")
  foreach(build float fixed)
    if(build STREQUAL "float")
      set(image $<TARGET_FILE:slosh_pil>)
      set(suffix "")
      set(verdict ": match")
    else()
      set(image $<TARGET_FILE:slosh_pil_q31>)
      set(suffix "_q31")
      set(verdict "0 of [0-9]+ output frames differ.*bit-identical, match")
    endif()
    set(pil ${SLOSH_HOST_TOOL} pil --build ${build} --elf ${image} --qemu ${QEMU_SYSTEM_ARM})
    add_test(NAME pil${suffix}_line COMMAND ${pil} --scenario line)
    add_test(NAME pil${suffix}_stop_on_silent_host COMMAND ${pil} --scenario stop)
    add_test(NAME pil${suffix}_link_faults
      COMMAND ${pil} --corrupt-every 7 --repeat-every 11 --silence-from 500 --silence-ticks 150)
    set_tests_properties(pil${suffix}_line PROPERTIES PASS_REGULAR_EXPRESSION "frames=2500 .*timeouts=0.*\n.*${verdict}")
    set_tests_properties(pil${suffix}_stop_on_silent_host PROPERTIES
      PASS_REGULAR_EXPRESSION "frames=300 .*timeouts=1.*\n.*${verdict}")
    set_tests_properties(pil${suffix}_link_faults PROPERTIES
      PASS_REGULAR_EXPRESSION "bad_crc=[1-9][0-9]* .*repeated=[1-9][0-9]* .*gaps=[1-9][0-9]* .*timeouts=1.*\n.*${verdict}")
    set_tests_properties(pil${suffix}_line pil${suffix}_stop_on_silent_host pil${suffix}_link_faults PROPERTIES TIMEOUT 300)
  endforeach()
endif()
