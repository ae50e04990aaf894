# LCM nodes of the simulation: the only code that includes LCM headers.
#   slosh_sim_node_common   URL rules, waiting, message content checks (C, generated C types)
#   slosh-ctrl-node-double / -float / -fixed   the controller tick of one build (C)
add_library(slosh_sim_node_common STATIC node_common.c msg_check.c)
target_include_directories(slosh_sim_node_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_node_common PUBLIC slosh_lcm_c slosh_fw_common m)
target_compile_options(slosh_sim_node_common PRIVATE -Wall -Wextra)

# One controller node per build, from the same sources (the node logic is a
# library per build, so the double one can also run in-process over memq).
function(slosh_add_ctrl_node build fw)
  add_library(slosh_ctrl_node_${build} STATIC ctrl_node.c law_file.c)
  target_link_libraries(slosh_ctrl_node_${build} PUBLIC slosh_sim_node_common ${fw})
  target_compile_options(slosh_ctrl_node_${build} PRIVATE -Wall -Wextra)
  add_executable(slosh-ctrl-node-${build} ctrl_node_main.c)
  target_link_libraries(slosh-ctrl-node-${build} PRIVATE slosh_ctrl_node_${build})
  target_compile_options(slosh-ctrl-node-${build} PRIVATE -Wall -Wextra)
endfunction()
slosh_add_ctrl_node(double slosh_fw_f64)
slosh_add_ctrl_node(float slosh_fw_f32)
slosh_add_ctrl_node(fixed slosh_fw_design)
target_compile_definitions(slosh_ctrl_node_fixed PRIVATE SLOSH_NODE_FIXED=1)

# The simulator: arm, tray, plant and the lockstep clock (C++, generated C types).
add_library(slosh_sim_arm_node STATIC arm_sim_node.cpp)
target_include_directories(slosh_sim_arm_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_arm_node PUBLIC slosh_sim_node_common slosh_sim_arm slosh_sim_plant slosh_host_lib)
target_compile_options(slosh_sim_arm_node PRIVATE -Wall -Wextra)
add_executable(slosh-arm-sim arm_sim_main.cpp)
target_link_libraries(slosh-arm-sim PRIVATE slosh_sim_arm_node)

# An LCM log of a run as CSV tables (used by `slosh log` and `slosh sim`).
add_executable(slosh-log-export log_export_main.cpp)
target_link_libraries(slosh-log-export PRIVATE slosh_sim_node_common)
target_compile_options(slosh-log-export PRIVATE -Wall -Wextra)

# Where the simulation's time goes (figures, not a test).
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE slosh_sim_arm_node slosh_ctrl_node_double)

# The HIL bridge: a board on a serial link (or QEMU's TCP serial port) in the
# controller's place, faults injected on the host side of the link.
add_executable(slosh-hil-bridge hil_bridge_main.cpp)
target_link_libraries(slosh-hil-bridge PRIVATE slosh_sim_node_common slosh_host_target)
target_compile_options(slosh-hil-bridge PRIVATE -Wall -Wextra)

# The renderer node: a run's log rendered, the virtual camera's figures (C++, generated C types).
add_executable(slosh-render render_main.cpp render_node.cpp)
target_link_libraries(slosh-render PRIVATE slosh_sim_node_common slosh_sim_render slosh_sim_vision slosh_sim_arm slosh_sim_plant slosh_host_lib)
target_compile_options(slosh-render PRIVATE -Wall -Wextra)
