# Golden-trace generators: the tick on the images' built-in scenario in the
# double, float and fixed builds, and the estimators on a measured motion.
# The committed traces live beside this file; test_golden diffs fresh runs
# against them, scripts/golden.sh regenerates them.
set(SLOSH_MCU_DIR ${CMAKE_SOURCE_DIR}/firmware/mcu)

function(slosh_add_golden_tick name core scenario)
  add_executable(${name} tick_trace.c ${SLOSH_MCU_DIR}/${scenario} ${ARGN})
  target_include_directories(${name} PRIVATE ${SLOSH_MCU_DIR})
  target_link_libraries(${name} PRIVATE ${core})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

slosh_add_golden_tick(golden_tick_f64 slosh_fw_f64 scenario_float.c ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_scenario_f32.c)
slosh_add_golden_tick(golden_tick_f32 slosh_fw_f32 scenario_float.c ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_scenario_f32.c)
slosh_add_golden_tick(golden_tick_q31 slosh_fw_scenario_q31 scenario_q31.c)
target_compile_definitions(golden_tick_q31 PRIVATE SLOSH_TICK_FIXED=1)

add_executable(golden_estimator estimator_trace.cpp)
target_link_libraries(golden_estimator PRIVATE slosh_host_lib)
target_compile_options(golden_estimator PRIVATE -Wall -Wextra)
