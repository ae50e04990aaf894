# The simulation: arm and liquid plant libraries (plain structs, no LCM), the
# scene, the renderer (the only GL user) and the virtual camera, the relay's
# socket shim, and the LCM node executables, the only LCM users.
add_subdirectory(arm)
add_subdirectory(plant)
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(vision)
add_subdirectory(relay)
add_subdirectory(nodes)
