# Cortex-M4F controller image for QEMU's mps2-an386 machine.
add_executable(slosh_controller
  startup_mps2_an386.c
  semihosting.c
  controller_main.c
)
set_target_properties(slosh_controller PROPERTIES
  SUFFIX ".elf"
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(slosh_controller PRIVATE slosh_core_f32)
target_compile_options(slosh_controller PRIVATE -Wall -Wextra -Wdouble-promotion)
target_link_options(slosh_controller PRIVATE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
  -Wl,-Map=${CMAKE_BINARY_DIR}/slosh_controller.map)
set_property(TARGET slosh_controller APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
add_custom_command(TARGET slosh_controller POST_BUILD
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:slosh_controller>
  VERBATIM)

# Processor-in-the-loop image: lockstep ticks over semihosting FIFOs (host bridge: slosh pil).
add_executable(slosh_pil startup_mps2_an386.c semihosting.c pil_main.c)
set_target_properties(slosh_pil PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(slosh_pil PRIVATE slosh_core_f32)
target_compile_options(slosh_pil PRIVATE -Wall -Wextra -Wdouble-promotion)
target_link_options(slosh_pil PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

# Instruction counts per tick and per part (run: scripts/bench.sh, or the CTest below).
add_executable(slosh_bench startup_mps2_an386.c semihosting.c bench_main.c)
set_target_properties(slosh_bench PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(slosh_bench PRIVATE slosh_core_f32)
target_compile_options(slosh_bench PRIVATE -Wall -Wextra -Wdouble-promotion)
target_link_options(slosh_bench PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

# Image checks (run on the host by CTest): no heap, no stdio, size budget.
add_test(NAME controller_image_check
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh $<TARGET_FILE:slosh_controller>)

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
if(QEMU_SYSTEM_ARM)
  add_test(NAME controller_qemu_smoke
    COMMAND ${QEMU_SYSTEM_ARM} -M mps2-an386 -nographic -monitor none
            -semihosting-config enable=on,target=native -icount shift=0,sleep=off
            -kernel $<TARGET_FILE:slosh_controller>)
  set_tests_properties(controller_qemu_smoke PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "ticks [0-9]+.*, ok")
  add_test(NAME controller_instruction_counts
    COMMAND ${QEMU_SYSTEM_ARM} -M mps2-an386 -nographic -monitor none
            -semihosting-config enable=on,target=native -icount shift=0,sleep=off
            -kernel $<TARGET_FILE:slosh_bench>)
  set_tests_properties(controller_instruction_counts PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "full tick: [0-9]+ instructions")
endif()

# Processor-in-the-loop runs (need the host tool, built by the host preset first).
if(QEMU_SYSTEM_ARM AND EXISTS "${SLOSH_HOST_TOOL}")
  set(pil ${SLOSH_HOST_TOOL} pil --elf $<TARGET_FILE:slosh_pil> --qemu ${QEMU_SYSTEM_ARM})
  add_test(NAME pil_line COMMAND ${pil} --scenario line)
  add_test(NAME pil_stop_on_silent_host COMMAND ${pil} --scenario stop)
  add_test(NAME pil_link_faults COMMAND ${pil} --corrupt-every 7 --repeat-every 11 --silence-from 500 --silence-ticks 150)
  set_tests_properties(pil_line PROPERTIES PASS_REGULAR_EXPRESSION "frames=2500 .*timeouts=0.*\n.*: match")
  set_tests_properties(pil_stop_on_silent_host PROPERTIES PASS_REGULAR_EXPRESSION "frames=300 .*timeouts=1.*\n.*: match")
  set_tests_properties(pil_link_faults PROPERTIES
    PASS_REGULAR_EXPRESSION "bad_crc=[1-9][0-9]* .*repeated=[1-9][0-9]* .*gaps=[1-9][0-9]* .*timeouts=1.*\n.*: match")
  set_tests_properties(pil_line pil_stop_on_silent_host pil_link_faults PROPERTIES TIMEOUT 300)
endif()
