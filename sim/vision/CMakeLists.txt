# Virtual camera measurement: the liquid line along the container wall from
# the container camera's pixels, as a height through the intrinsics. No GL:
# it reads images, whoever made them.
add_library(slosh_sim_vision STATIC liquid_line.cpp)
target_include_directories(slosh_sim_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_vision PUBLIC slosh_sim_scene)
target_compile_options(slosh_sim_vision PRIVATE -Wall -Wextra -Wpedantic)
