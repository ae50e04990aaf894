# The simulation: arm and liquid plant libraries (plain structs, no LCM) and
# the LCM node executables, the only LCM users.
add_subdirectory(relay)
add_subdirectory(nodes)
