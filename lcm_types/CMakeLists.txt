# The LCM message types of the simulation (package slosh): one .lcm per type.
# Generated C (controller node) and C++ (simulator nodes) in the build tree.
include(${PROJECT_SOURCE_DIR}/cmake/lcm_gen.cmake)
file(GLOB SLOSH_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
slosh_lcm_generate(slosh_lcm_c slosh_lcm_cpp ${SLOSH_LCM_TYPES})
