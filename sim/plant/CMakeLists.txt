# Reference liquid plant: the double firmware model integrated with adaptive
# Dormand-Prince steps for every container on a tray. Links the double
# firmware and Eigen only (no host library, no LCM, no GL).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(slosh_sim_plant STATIC liquid_plant.cpp)
target_include_directories(slosh_sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_sim_plant PUBLIC slosh_fw_f64 Eigen3::Eigen)
target_compile_options(slosh_sim_plant PRIVATE -Wall -Wextra -Wpedantic)

# Throughput of the plant (container-ticks per second), printed, not asserted.
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE slosh_sim_plant)
target_compile_options(bench_plant PRIVATE -Wall -Wextra -Wpedantic)
