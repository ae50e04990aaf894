# arm/  slosh_sim_arm  joint servo dynamics and the simulated arm carrying the
# tray (IK per tick, servo, FK of the actual joints): uses slosh_robot only.
add_library(slosh_sim_arm STATIC joint_servo.cpp arm_sim.cpp)
target_include_directories(slosh_sim_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_arm PUBLIC slosh_robot)
target_compile_options(slosh_sim_arm PRIVATE -Wall -Wextra -Wpedantic)
