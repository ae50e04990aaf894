# Simulation tests: one program per module, each linking its library alone.
slosh_add_gtest(test_joint_servo slosh_sim_arm)
slosh_add_gtest(test_arm_sim slosh_sim_arm)
