# Firmware tests: they link firmware libraries only. The double build is the
# reference; the fixed-point twins are checked against it through the designer.
foreach(t test_params test_mode_oracles test_mode_physics test_heights test_estimator test_fir test_planner
          test_tilt test_ctrl test_link test_session)
  slosh_add_gtest(${t} slosh_fw_f64)
endforeach()
# The type-free session logic, against the type-free library alone.
slosh_add_gtest(test_session_link slosh_fw_common)
# The HIL image's ring buffer, watchdog logic and report frames.
slosh_add_gtest(test_hil_parts slosh_fw_common)
foreach(t test_fx test_fir_q31 test_planner_q31 test_tilt_q31 test_ctrl_q31 test_ctrl_limits test_session_q31)
  slosh_add_gtest(${t} slosh_fw_design)
endforeach()
