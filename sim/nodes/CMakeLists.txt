# LCM nodes of the simulation: the only code that includes LCM headers.
#   slosh_sim_node_common   URL rules, waiting, message content checks (C, generated C types)
#   slosh-ctrl-node-double / -float / -fixed   the controller tick of one build (C)
add_library(slosh_sim_node_common STATIC node_common.c msg_check.c)
target_include_directories(slosh_sim_node_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_node_common PUBLIC slosh_lcm_c m)
target_compile_options(slosh_sim_node_common PRIVATE -Wall -Wextra)

# One controller node per build, from the same sources.
function(slosh_add_ctrl_node name)
  add_executable(${name} ctrl_node_main.c ctrl_node.c)
  target_link_libraries(${name} PRIVATE slosh_sim_node_common ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()
slosh_add_ctrl_node(slosh-ctrl-node-double slosh_fw_f64)
slosh_add_ctrl_node(slosh-ctrl-node-float slosh_fw_f32)
slosh_add_ctrl_node(slosh-ctrl-node-fixed slosh_fw_design)
target_compile_definitions(slosh-ctrl-node-fixed PRIVATE SLOSH_NODE_FIXED=1)

# The simulator: arm, tray, plant and the lockstep clock (C++, generated C types).
add_library(slosh_sim_arm_node STATIC arm_sim_node.cpp)
target_include_directories(slosh_sim_arm_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_arm_node PUBLIC slosh_sim_node_common slosh_sim_arm slosh_sim_plant slosh_host_lib)
target_compile_options(slosh_sim_arm_node PRIVATE -Wall -Wextra)
add_executable(slosh-arm-sim arm_sim_main.cpp)
target_link_libraries(slosh-arm-sim PRIVATE slosh_sim_arm_node)

# The renderer node: a run's log rendered, the virtual camera's figures (C++, generated C types).
add_executable(slosh-render render_main.cpp render_node.cpp)
target_link_libraries(slosh-render PRIVATE slosh_sim_node_common slosh_sim_render slosh_sim_vision slosh_sim_arm slosh_sim_plant slosh_host_lib)
target_compile_options(slosh-render PRIVATE -Wall -Wextra)
