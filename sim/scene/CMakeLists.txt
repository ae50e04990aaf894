# What the renderer draws and the virtual camera measures, without GL: the
# liquid's free surface from the plant's mode states, the pinhole cameras
# (intrinsics, pose, JSON), and the state of one scene in plain structs.
# Links the double firmware (mode parameters), Eigen and the robot
# kinematics; no LCM, no GL.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
add_library(slosh_sim_scene STATIC free_surface.cpp camera.cpp scene_state.cpp)
target_include_directories(slosh_sim_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_scene PUBLIC slosh_fw_f64 slosh_robot Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(slosh_sim_scene PRIVATE -Wall -Wextra -Wpedantic)
