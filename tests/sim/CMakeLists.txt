# Simulation tests: one program per module (arm servo, arm, liquid plant), and
# the LCM nodes end to end.
slosh_add_gtest(test_joint_servo slosh_sim_arm)
slosh_add_gtest(test_arm_sim slosh_sim_arm)
slosh_add_gtest(test_liquid_plant slosh_sim_plant slosh_host_lib)
