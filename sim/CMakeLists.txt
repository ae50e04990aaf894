# The simulation: arm and liquid plant libraries (plain structs, no LCM), the
# relay's socket shim, and the LCM node executables, the only LCM users.
add_subdirectory(arm)
add_subdirectory(plant)
add_subdirectory(relay)
add_subdirectory(nodes)
