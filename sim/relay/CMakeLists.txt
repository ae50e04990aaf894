# The LCM relay's socket options (LD_PRELOAD into lcm.lcm.TCPService): no Nagle
# delay on its connections, loopback only. Started by the simulation's relay launcher.
# Loaded into the JVM: never built with the sanitizer flags of a host-asan build
# (a sanitizer runtime must come first in a process, which java's is not).
set_property(DIRECTORY PROPERTY COMPILE_OPTIONS "")
set_property(DIRECTORY PROPERTY LINK_OPTIONS "")
add_library(slosh_relay_shim SHARED relay_shim.c)
target_link_libraries(slosh_relay_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(slosh_relay_shim PRIVATE -Wall -Wextra)
set_target_properties(slosh_relay_shim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
