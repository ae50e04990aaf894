# Firmware tests: they link firmware libraries only. The double build is the
# reference; the fixed-point twins are checked against it through the designer.
foreach(t test_params test_mode_oracles test_mode_physics test_heights test_estimator test_fir test_planner
          test_liquid test_tilt test_ctrl test_link test_session)
  slosh_add_gtest(${t} slosh_fw_f64)
endforeach()
# The type-free session logic, against the type-free library alone.
slosh_add_gtest(test_session_link slosh_fw_common)
# The HIL image's ring buffer, watchdog logic and report frames.
slosh_add_gtest(test_hil_parts slosh_fw_common)
foreach(t test_fx test_fir_q31 test_planner_q31 test_tilt_q31 test_ctrl_q31 test_ctrl_limits test_session_q31
          test_ctrl_estimator
          test_law_q31)
  slosh_add_gtest(${t} slosh_fw_design)
endforeach()
# The law player in the double and in the float build (one source, two programs).
slosh_add_gtest(test_law slosh_fw_f64)
add_executable(test_law_f32 ${CMAKE_CURRENT_SOURCE_DIR}/test_law.cpp)
target_link_libraries(test_law_f32 PRIVATE slosh_fw_f32 GTest::gtest_main)
target_compile_options(test_law_f32 PRIVATE -Wall -Wextra)
gtest_discover_tests(test_law_f32 DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
