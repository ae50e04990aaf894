# The LCM relay's socket options (LD_PRELOAD into lcm.lcm.TCPService): no Nagle
# delay on its connections, loopback only. Started by the simulation's relay launcher.
add_library(slosh_relay_shim SHARED relay_shim.c)
target_link_libraries(slosh_relay_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(slosh_relay_shim PRIVATE -Wall -Wextra)
set_target_properties(slosh_relay_shim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
