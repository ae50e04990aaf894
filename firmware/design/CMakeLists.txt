# Host-only fixed-point design (double): Q formats, multipliers and shifts
# from the float model and limits, and the SI <-> fixed conversions of
# setpoints, outputs and excitations. Never part of an MCU image (the cross
# build does not define this target).
add_library(slosh_fw_design STATIC slosh_qdesign.c)
target_include_directories(slosh_fw_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(slosh_fw_design PRIVATE ${SLOSH_FW_WARNINGS} -ffp-contract=off)
target_link_libraries(slosh_fw_design PUBLIC slosh_fw_f64 slosh_fw_q31)
