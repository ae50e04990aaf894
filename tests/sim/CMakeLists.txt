# Simulation tests: the reference liquid plant against the double estimator
# (paper paths from the host library) and analytic solutions.
slosh_add_gtest(test_liquid_plant slosh_sim_plant slosh_host_lib)
