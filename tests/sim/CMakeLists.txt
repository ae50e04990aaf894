# Simulation tests: one program per module (arm servo, arm, liquid plant), and
# the LCM nodes end to end.
slosh_add_gtest(test_joint_servo slosh_sim_arm)
slosh_add_gtest(test_arm_sim slosh_sim_arm)
slosh_add_gtest(test_liquid_plant slosh_sim_plant slosh_host_lib)

# End to end through the relay, in a network namespace (the tool and its nodes).
slosh_add_gtest(test_sim_e2e)
target_compile_definitions(test_sim_e2e PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>")
add_dependencies(test_sim_e2e slosh slosh-arm-sim slosh-ctrl-node-double slosh-ctrl-node-float slosh-ctrl-node-fixed
                 slosh_relay_shim slosh-log-export)

# Renderer, scene and virtual camera (OSMesa, in process; the determinism test
# runs its own program again under other LP_NUM_THREADS).
slosh_add_gtest(test_render slosh_sim_render slosh_sim_plant)
target_compile_definitions(test_render PRIVATE SLOSH_TEST_SELF="$<TARGET_FILE:test_render>")
slosh_add_gtest(test_free_surface slosh_sim_scene slosh_sim_plant)
slosh_add_gtest(test_vision slosh_sim_vision slosh_sim_render slosh_sim_plant)
slosh_add_gtest(test_render_node slosh_sim_render)
target_compile_definitions(test_render_node PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>" SLOSH_RENDER_PATH="$<TARGET_FILE:slosh-render>")
add_dependencies(test_render_node slosh slosh-render slosh-arm-sim slosh-ctrl-node-float slosh_relay_shim)

# URL rules and message content checks of the nodes.
slosh_add_gtest(test_msg_check slosh_sim_node_common)
slosh_add_gtest(test_sim_scenario slosh_host_lib)

# The HIL serial transport against a pty pair, and the bridge's refusal of a
# port without a board of its protocol (the test plays the board).
slosh_add_gtest(test_hil_serial slosh_host_target slosh_fw_common)
target_compile_definitions(test_hil_serial PRIVATE SLOSH_BRIDGE_PATH="$<TARGET_FILE:slosh-hil-bridge>")
add_dependencies(test_hil_serial slosh-hil-bridge)

# The HIL image over its UART with no simulator (receive pacing, TIMING frames,
# a law load refused once armed): built here, run by the arm-m4f preset with
# the image in SLOSH_HIL_ELF (firmware/mcu/hil_images.cmake, bin/test_hil_board); no CTest entry in
# the host suite, which has no image.
add_executable(test_hil_board test_hil_board.cpp)
target_link_libraries(test_hil_board PRIVATE slosh_host_target slosh_fw_common GTest::gtest_main)
target_compile_options(test_hil_board PRIVATE -Wall -Wextra)
