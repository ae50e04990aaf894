# robot/  slosh_robot  Comau Smart-Six kinematics and limits: plain C++17 and
# Eigen, nothing else (no firmware, no host library, no LCM, no GL).
add_library(slosh_robot STATIC smart_six.cpp smart_six_ik.cpp)
target_include_directories(slosh_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_robot PUBLIC Eigen3::Eigen)
target_compile_options(slosh_robot PRIVATE ${SLOSH_HOST_WARNINGS})

# Figures only (IK solves per second), not a test.
add_executable(bench_robot bench_robot.cpp)
target_link_libraries(bench_robot PRIVATE slosh_robot)
target_compile_options(bench_robot PRIVATE ${SLOSH_HOST_WARNINGS})
