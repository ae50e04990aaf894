# Off-screen renderer (OSMesa, llvmpipe): the only GL user. Draws a scene
# state (arm, tray, containers, liquid free surface) through a pinhole camera
# into an RGB image; PNG files and contact sheets. libOSMesa exports the GL
# entry points, so no libGL is linked.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED osmesa)
find_package(PNG REQUIRED)

add_library(slosh_sim_render STATIC renderer.cpp image_io.cpp)
target_include_directories(slosh_sim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(slosh_sim_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(slosh_sim_render PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(slosh_sim_render PUBLIC slosh_sim_scene PRIVATE ${OSMESA_LIBRARIES} PNG::PNG)
target_compile_options(slosh_sim_render PRIVATE -Wall -Wextra -Wpedantic)

# Frames per second at 640 x 480 (arm + 1 container, arm + 8), printed, not asserted.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE slosh_sim_render)
target_compile_options(bench_render PRIVATE -Wall -Wextra -Wpedantic)
