# Simulation libraries (C++17, plain structs, no LCM), one folder per target.
add_subdirectory(arm)
