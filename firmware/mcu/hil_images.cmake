# The HIL image pair: the controller tick on its own SysTick, the framed link
# over CMSDK UART0 (interrupts, byte rings), the CMSDK watchdog, counters on
# request (hil_main.c). Host bridge: slosh hil (host_tools/target, sim/nodes).
foreach(build float q31)
  set(target slosh_hil)
  if(build STREQUAL "q31")
    set(target slosh_hil_q31)
  endif()
  set(data)
  set(law_data q31)
  if(build STREQUAL "float")
    set(data ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_scenario_f32.c)
    set(law_data f32)
  endif()
  # The built-in planned law (slosh law --builtin), played on LAW_START.
  add_executable(${target} hil_startup.c hil_board.c hil_main.c scenario_${build}.c ${data}
                 scenario_law_${build}.c ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_builtin_law_${law_data}.c)
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  if(build STREQUAL "q31")
    target_link_libraries(${target} PRIVATE slosh_fw_scenario_q31)
    target_compile_definitions(${target} PRIVATE SLOSH_TICK_FIXED=1)
  else()
    target_link_libraries(${target} PRIVATE slosh_fw_f32)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wdouble-promotion)
  target_link_options(${target} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
    -Wl,-Map=${CMAKE_BINARY_DIR}/${target}.map)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
endforeach()
add_test(NAME hil_image_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh $<TARGET_FILE:slosh_hil>)
add_test(NAME hil_q31_image_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_image.sh --no-float $<TARGET_FILE:slosh_hil_q31>)

# End to end under QEMU (needs the host build's slosh, slosh-hil-bridge, slosh-arm-sim and the
# LCM relay): every fault scenario alone, then a 60 000-tick pass with all of them, each inside
# a network namespace (the relay binds every interface). A run passes when the tool's verdict
# holds: every counter equals the count the injected faults must cause, every board output
# finite and within the active limits, every stop at rest before the resume, the simulator's
# expected exit, the board at rest at the end. Bad input exits 2.
# The image of a build (float or fixed) as a generator expression, into `var`.
function(hil_image var build)
  if(build STREQUAL "fixed")
    set(${var} $<TARGET_FILE:slosh_hil_q31> PARENT_SCOPE)
  else()
    set(${var} $<TARGET_FILE:slosh_hil> PARENT_SCOPE)
  endif()
endfunction()

if(slosh_have_qemu AND SLOSH_HOST_TOOL)
  set(hil_run ${CMAKE_SOURCE_DIR}/scripts/netns_run.sh ${SLOSH_HOST_TOOL} hil --qemu)
  foreach(fault corrupt drop duplicate reorder delay freeze cut host-restart board-reset)
    foreach(build float fixed)
      hil_image(elf ${build})
      # The float image for the stream faults, both images for the rest (CI time).
      if(build STREQUAL "fixed" AND fault MATCHES "^(drop|duplicate|reorder)$")
        continue()
      endif()
      add_test(NAME hil_${build}_${fault}
        COMMAND ${hil_run} --build ${build} --elf ${elf} --ticks 6000 --fault ${fault}
                --out-dir ${CMAKE_BINARY_DIR}/hil_runs/${build}_${fault})
      set_tests_properties(hil_${build}_${fault} PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
    endforeach()
  endforeach()
  # The built-in planned law on both images (LAW_START): the verdict adds every OUTPUT sample of
  # the played law against the plan (rotation centre and gamma within 1e-6 m, rad).
  foreach(build float fixed)
    hil_image(elf ${build})
    add_test(NAME hil_${build}_law
      COMMAND ${hil_run} --build ${build} --elf ${elf} --ticks 4000 --scenario law
              --out-dir ${CMAKE_BINARY_DIR}/hil_runs/${build}_law)
    set_tests_properties(hil_${build}_law PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  endforeach()
  # A law planned here (`slosh plan`: a vertical arch with a quarter turn, PMD model), loaded
  # into each image over the link (LAW_LOAD) and played; the same verdict against its plan.
  set(hil_plan ${CMAKE_BINARY_DIR}/hil_runs/arch_plan)
  add_test(NAME hil_plan_for_load
    COMMAND ${SLOSH_HOST_TOOL} plan --path arch --arch-radius 0.2 --arch-gamma 90 --theta-end-deg 90
            --eta-max 0.02 --model pmd --out-dir ${hil_plan})
  set_tests_properties(hil_plan_for_load PROPERTIES FIXTURES_SETUP hil_plan TIMEOUT 120)
  foreach(build float fixed)
    hil_image(elf ${build})
    add_test(NAME hil_${build}_law_loaded
      COMMAND ${hil_run} --build ${build} --elf ${elf} --ticks 4000 --scenario law --law ${hil_plan}
              --out-dir ${CMAKE_BINARY_DIR}/hil_runs/${build}_law_loaded)
    set_tests_properties(hil_${build}_law_loaded PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE FIXTURES_REQUIRED hil_plan)
  endforeach()
  # --law without the law scenario, a folder that holds no plan, a plan of two containers.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/hil_runs/two_containers)
  file(WRITE ${CMAKE_BINARY_DIR}/hil_runs/two_containers/plan.json
       "{\"problem\": {\"containers\": 2, \"tray_offset\": [0, 0], \"radius\": 0.049, \"fill_height\": 0.078}}\n")
  file(WRITE ${CMAKE_BINARY_DIR}/hil_runs/two_containers/law.csv "t,x,y,z,theta\n")
  foreach(bad "--law;${hil_plan}" "--scenario;law;--law;/nonexistent" "--scenario;law;--law;${CMAKE_BINARY_DIR}/hil_runs/two_containers")
    string(REPLACE "${CMAKE_BINARY_DIR}/hil_runs/" "" id "${bad}")
    string(MAKE_C_IDENTIFIER "${id}" id)
    add_test(NAME hil_bad_law${id}
      COMMAND sh -c "tool=\"$0\"; elf=\"$1\"; shift; \"$tool\" hil --qemu --elf \"$elf\" \"$@\" --out-dir ${CMAKE_BINARY_DIR}/hil_runs/bad_law; test $? -eq 2"
              ${SLOSH_HOST_TOOL} $<TARGET_FILE:slosh_hil> ${bad})
  endforeach()
  add_test(NAME hil_float_60000_ticks_every_fault
    COMMAND ${hil_run} --build float --elf $<TARGET_FILE:slosh_hil> --ticks 60000
            --fault corrupt,drop,duplicate,reorder,delay,freeze,cut,host-restart,board-reset
            --out-dir ${CMAKE_BINARY_DIR}/hil_runs/float_60000)
  set_tests_properties(hil_float_60000_ticks_every_fault PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  # Its report lists every trial in order, each with the expected outcome, and places every bad
  # frame in a status during the fault that makes its kind: CRC errors in the corrupt trial,
  # repeats in the duplicate one, out-of-order frames in the reorder one (5 each).
  add_test(NAME hil_float_60000_trial_outcomes
    COMMAND python3 -c "import json,sys
b = json.load(open(sys.argv[1]))
t = b['trials']
names = [x['fault'] for x in t]
kinds = {'bad_crc': 'corrupt', 'repeated': 'duplicate', 'out_of_order': 'reorder', 'truncated': '', 'oversized': '', 'bad_type': ''}
seen = {k: 0 for k in kinds}
placed = True
for e in b['bad_frame_events']:
    for k, f in kinds.items():
        seen[k] += e[k]
        placed = placed and (e[k] == 0 or (f != '' and e['fault'].split(' ')[0] == f))
ok = names == sys.argv[2].split(',') and all(x['ok'] for x in t) and placed and sum(seen.values()) == b['frames_bad'] and seen['bad_crc'] == seen['repeated'] == seen['out_of_order'] == 5
print('trials', names, 'bad frames by kind', seen, 'each in its fault' if placed else 'NOT each in its fault')
sys.exit(0 if ok else 1)"
            ${CMAKE_BINARY_DIR}/hil_runs/float_60000/bridge.json corrupt,drop,duplicate,reorder,delay,freeze,cut,host-restart,board-reset)
  set_tests_properties(hil_float_60000_trial_outcomes PROPERTIES DEPENDS hil_float_60000_ticks_every_fault TIMEOUT 30)
  # The image over its UART alone (tests/sim/test_hil_board.cpp, a host-build program).
  get_filename_component(host_bin "${SLOSH_HOST_TOOL}" DIRECTORY)
  foreach(build float fixed)
    hil_image(elf ${build})
    add_test(NAME hil_${build}_board_link
      COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns_run.sh ${CMAKE_COMMAND} -E env SLOSH_HIL_ELF=${elf}
              ${host_bin}/test_hil_board)
    set_tests_properties(hil_${build}_board_link PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  endforeach()
  foreach(bad "--port;/nonexistent/tty" "--port;/dev/null" "--qemu;--baud;12345" "--qemu;--fault;melt" "--qemu;--fault;cut,"
              "--qemu;--port;/dev/null"
              "--qemu;--scenario;law;--fault;cut" "--qemu;--plan-tolerance;1e-6")
    string(MAKE_C_IDENTIFIER "${bad}" id)
    add_test(NAME hil_bad_input${id}
      COMMAND sh -c "\"$0\" hil \"$@\" --out-dir ${CMAKE_BINARY_DIR}/hil_runs/bad; test $? -eq 2" ${SLOSH_HOST_TOOL} ${bad})
  endforeach()
endif()
