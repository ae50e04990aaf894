# Simulation (C++17), one target per folder; plain structs at the boundaries, no LCM or GL here:
#   plant/   slosh_sim_plant   the reference liquid plant (double firmware model, adaptive steps)
add_subdirectory(plant)
