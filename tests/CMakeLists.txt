# Unit and integration tests (GoogleTest, registered with CTest).
find_package(GTest REQUIRED)
include(GoogleTest)

set(SLOSH_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_subdirectory(golden)

# Float build of the estimator, run as a separate program so that the float
# and double libraries (same C symbols) never meet in one binary.
add_executable(float_trace_dump unit/float_trace_dump.c)
target_link_libraries(float_trace_dump PRIVATE slosh_core_f32)

function(slosh_add_test name)
  add_executable(${name} unit/${name}.cpp)
  target_link_libraries(${name} PRIVATE slosh_host GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SLOSH_TEST_DATA_DIR="${SLOSH_TEST_DATA_DIR}"
    SLOSH_CLI_PATH="$<TARGET_FILE:slosh>"
    SLOSH_FLOAT_DUMP_PATH="$<TARGET_FILE:float_trace_dump>")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

slosh_add_test(test_params)
slosh_add_test(test_model_oracles)
slosh_add_test(test_model_physics)
slosh_add_test(test_heights)
slosh_add_test(test_estimator)
slosh_add_test(test_integration_accuracy)
slosh_add_test(test_paper_paths)
slosh_add_test(test_motion_csv)
slosh_add_test(test_float_build)
slosh_add_test(test_validation)
slosh_add_test(test_fir)
slosh_add_test(test_tilt)
slosh_add_test(test_ctrl)
slosh_add_test(test_ctrl_limits)
slosh_add_test(test_tilt_experiments)
slosh_add_test(test_fixmath)
slosh_add_test(test_link)
slosh_add_test(test_session)
slosh_add_test(test_cli)
add_dependencies(test_cli slosh)
slosh_add_test(test_cli_height_range)
add_dependencies(test_cli_height_range slosh)
slosh_add_test(test_cli_robustness)
add_dependencies(test_cli_robustness slosh)
slosh_add_test(test_cli_input)
add_dependencies(test_cli_input slosh)
add_dependencies(test_float_build float_trace_dump)

find_package(PkgConfig REQUIRED)
pkg_check_modules(PNG REQUIRED libpng)
target_include_directories(test_cli PRIVATE ${PNG_INCLUDE_DIRS})
target_link_libraries(test_cli PRIVATE ${PNG_LIBRARIES})
slosh_add_test(test_estimator_q31)
slosh_add_test(test_fir_q31)
slosh_add_test(test_tilt_q31)
slosh_add_test(test_planner_q31)
slosh_add_test(test_ctrl_q31)
target_link_libraries(test_ctrl_q31 PRIVATE slosh_scenario_q31_data)
target_compile_definitions(test_ctrl_q31 PRIVATE SLOSH_GENERATED_DIR="${CMAKE_SOURCE_DIR}/firmware/generated")
slosh_add_test(test_golden)
add_dependencies(test_golden golden_tick_f64 golden_tick_f32 golden_tick_q31 golden_estimator)
target_compile_definitions(test_golden PRIVATE
  SLOSH_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  SLOSH_GOLDEN_TICK_F64="$<TARGET_FILE:golden_tick_f64>"
  SLOSH_GOLDEN_TICK_F32="$<TARGET_FILE:golden_tick_f32>"
  SLOSH_GOLDEN_TICK_Q31="$<TARGET_FILE:golden_tick_q31>"
  SLOSH_GOLDEN_ESTIMATOR="$<TARGET_FILE:golden_estimator>")
slosh_add_test(test_ctrl_runner)
