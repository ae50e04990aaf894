# Host tests: the host library, the slosh tool end to end, and the float
# build of the firmware, run as a separate program (float_trace_dump) so that
# the float and double libraries (same C symbols) never meet in one binary.
add_executable(float_trace_dump float_trace_dump.c)
target_link_libraries(float_trace_dump PRIVATE slosh_fw_f32)

function(slosh_add_host_test name)
  slosh_add_gtest(${name} slosh_host_lib ${ARGN})
  target_compile_definitions(${name} PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>"
    SLOSH_FLOAT_DUMP_PATH="$<TARGET_FILE:float_trace_dump>")
endfunction()

foreach(t test_integration_accuracy test_paper_paths test_motion_csv test_validation test_calibration test_tilt_experiments
          test_estimator_q31 test_ctrl_runner test_line_scenario test_multirate test_trig)
  slosh_add_host_test(${t})
endforeach()
target_compile_definitions(test_line_scenario PRIVATE SLOSH_GENERATED_DIR="${CMAKE_SOURCE_DIR}/firmware/generated")
target_link_libraries(test_line_scenario PRIVATE slosh_fw_scenario_q31)

slosh_add_host_test(test_float_build)
add_dependencies(test_float_build float_trace_dump)
add_dependencies(test_calibration float_trace_dump)

# End to end through the tool.
foreach(t test_cli test_cli_robustness test_cli_input)
  slosh_add_host_test(${t})
  add_dependencies(${t} slosh)
endforeach()
find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED libpng)
target_include_directories(test_cli PRIVATE ${PNG_INCLUDE_DIRS})
target_link_libraries(test_cli PRIVATE ${PNG_LIBRARIES})

slosh_add_host_test(test_golden)
add_dependencies(test_golden golden_tick_f64 golden_tick_f32 golden_tick_q31 golden_estimator)
target_compile_definitions(test_golden PRIVATE
  SLOSH_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden"
  SLOSH_GOLDEN_TICK_F64="$<TARGET_FILE:golden_tick_f64>"
  SLOSH_GOLDEN_TICK_F32="$<TARGET_FILE:golden_tick_f32>"
  SLOSH_GOLDEN_TICK_Q31="$<TARGET_FILE:golden_tick_q31>"
  SLOSH_GOLDEN_ESTIMATOR="$<TARGET_FILE:golden_estimator>")

# The arm kinematics library alone (Eigen only).
slosh_add_gtest(test_robot_kinematics slosh_robot)
# The offline planner (links NLopt through slosh_planner_lib).
slosh_add_host_test(test_planner_problem)
target_link_libraries(test_planner_problem PRIVATE slosh_planner_lib)
slosh_add_host_test(test_planner_cli)
target_link_libraries(test_planner_cli PRIVATE slosh_planner_lib)
add_dependencies(test_planner_cli slosh)
slosh_add_host_test(test_planner_volumes)
target_link_libraries(test_planner_volumes PRIVATE slosh_planner_lib)
slosh_add_host_test(test_planner_theta)
target_link_libraries(test_planner_theta PRIVATE slosh_planner_lib)
slosh_add_host_test(test_planner_robot)
target_link_libraries(test_planner_robot PRIVATE slosh_planner_lib slosh_robot)
# The planner's AVX2 unit gives AVX2 code only to its own kernel-tagged functions (where
# it is built: SLOSH_PLANNER_AVX2, host_tools/CMakeLists.txt).
if(SLOSH_PLANNER_AVX2)
  add_test(NAME planner_avx2_symbols
           COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DNM=${CMAKE_NM}
                   -DOBJECT=$<TARGET_OBJECTS:slosh_planner_avx2>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_avx2_symbols.cmake)
endif()

# The MCU images' built-in law (firmware/generated/slosh_builtin_law_*.c, compiled into the test).
slosh_add_host_test(test_law_source)
target_sources(test_law_source PRIVATE ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_builtin_law_f32.c
                                       ${CMAKE_SOURCE_DIR}/firmware/generated/slosh_builtin_law_q31.c)
target_link_libraries(test_law_source PRIVATE slosh_planner_lib)
target_compile_definitions(test_law_source PRIVATE SLOSH_GENERATED_DIR="${CMAKE_SOURCE_DIR}/firmware/generated")
add_dependencies(test_law_source slosh)
