# Simulation tests: one program per module (arm servo, arm, liquid plant), and
# the LCM nodes end to end.
slosh_add_gtest(test_joint_servo slosh_sim_arm)
slosh_add_gtest(test_arm_sim slosh_sim_arm)
slosh_add_gtest(test_liquid_plant slosh_sim_plant slosh_host_lib)

# End to end through the relay, in a network namespace (the tool and its nodes).
slosh_add_gtest(test_sim_e2e)
target_compile_definitions(test_sim_e2e PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>")
add_dependencies(test_sim_e2e slosh slosh-arm-sim slosh-ctrl-node-double slosh-ctrl-node-float slosh-ctrl-node-fixed
                 slosh_relay_shim)
