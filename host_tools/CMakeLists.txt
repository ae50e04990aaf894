# Host tools (C++17). One target per folder; the link lines are the rules:
#   lib/     slosh_host_lib      motion, CSV, paper paths, estimate runs, validation, plots, atomic
#                                outputs, the tick runner: uses the double firmware and the designer
#   target/  slosh_host_target   the PIL bridge to a controller image under QEMU: uses lib
#   planner/ slosh_planner_lib   the offline time-optimal planner: the only NLopt user; uses lib
#   cli/     slosh (executable)  the only place with argv, usage errors and exit codes: uses all
#   robot/   slosh_robot         Comau Smart-Six kinematics and limits: Eigen only (robot/CMakeLists.txt)
# Each folder's headers are visible only to the targets that link it, so lib
# cannot include cli or target code, and firmware sees none of it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
set(SLOSH_HOST_WARNINGS -Wall -Wextra -Wpedantic)
add_subdirectory(robot)

add_library(slosh_host_lib STATIC
  lib/motion_law.cpp
  lib/motion.cpp
  lib/paper_paths.cpp
  lib/differentiate.cpp
  lib/motion_csv.cpp
  lib/estimate_run.cpp
  lib/json.cpp
  lib/signal_cleanup.cpp
  lib/temp_dir.cpp
  lib/file_names.cpp
  lib/atomic_file.cpp
  lib/plot.cpp
  lib/trace_output.cpp
  lib/validation.cpp
  lib/calibration.cpp
  lib/tilt_experiments.cpp
  lib/sim_scenario.cpp
  lib/child_process.cpp
  lib/lcm_relay.cpp
  lib/sim_report.cpp
  lib/sim_plots.cpp
  lib/law_table.cpp
  lib/law_source.cpp
  lib/line_scenario.cpp
  lib/ctrl_runner.cpp
  lib/commanded_motion.cpp
)
target_include_directories(slosh_host_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(slosh_host_lib PUBLIC slosh_fw_design Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(slosh_host_lib PRIVATE ${SLOSH_HOST_WARNINGS})

add_library(slosh_host_target STATIC target/pil_bridge.cpp target/target_link.cpp)
target_include_directories(slosh_host_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/target)
target_link_libraries(slosh_host_target PUBLIC slosh_host_lib)
target_compile_options(slosh_host_target PRIVATE ${SLOSH_HOST_WARNINGS})

find_package(NLopt CONFIG REQUIRED)
# The planner's gradient runs, compiled a second time for AVX2 inside their unit
# (planner_simulation.hpp): an object library of its own, so that
# tests/host/check_avx2_symbols.cmake can read exactly that object file.
# SLOSH_PLANNER_AVX2 (GCC on x86-64) decides for both units and for that check; both
# are compiled with -ffp-contract=off, so that no instruction set the compiler may
# target contracts a product and a sum into an FMA (the kernels agree bit for bit).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(SLOSH_PLANNER_AVX2 ON)
else()
  set(SLOSH_PLANNER_AVX2 OFF)
endif()
set(SLOSH_PLANNER_AVX2 ${SLOSH_PLANNER_AVX2} PARENT_SCOPE)
add_library(slosh_planner_avx2 OBJECT planner/planner_simulation_avx2.cpp)
target_include_directories(slosh_planner_avx2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/planner)
target_link_libraries(slosh_planner_avx2 PRIVATE slosh_host_lib slosh_robot NLopt::nlopt)
target_compile_options(slosh_planner_avx2 PRIVATE ${SLOSH_HOST_WARNINGS} -ffp-contract=off)
target_compile_definitions(slosh_planner_avx2 PRIVATE SLOSH_PLANNER_AVX2_KERNEL=$<BOOL:${SLOSH_PLANNER_AVX2}>)
add_library(slosh_planner_lib STATIC
  planner/planner_bspline.cpp
  planner/planner_path.cpp
  planner/planner_problem.cpp
  $<TARGET_OBJECTS:slosh_planner_avx2>
  planner/planner_verify.cpp
  planner/planner.cpp
  planner/planner_output.cpp
  planner/planner_volumes.cpp
  planner/planner_builtin.cpp
  planner/planner_thesis_paths.cpp
  planner/robot_constraint.cpp
)
target_include_directories(slosh_planner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/planner)
target_link_libraries(slosh_planner_lib PUBLIC slosh_host_lib PRIVATE slosh_robot NLopt::nlopt)
target_compile_options(slosh_planner_lib PRIVATE ${SLOSH_HOST_WARNINGS})
target_compile_definitions(slosh_planner_lib PRIVATE SLOSH_PLANNER_AVX2_KERNEL=$<BOOL:${SLOSH_PLANNER_AVX2}>)
set_source_files_properties(planner/planner_problem.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

add_executable(slosh
  cli/main.cpp
  cli/cli_args.cpp
  cli/cmd_params.cpp
  cli/cmd_sim.cpp
  cli/cmd_log.cpp
  cli/cmd_render.cpp
  cli/cmd_hil.cpp
  cli/cmd_estimate.cpp
  cli/cmd_validate.cpp
  cli/cmd_bench.cpp
  cli/cmd_demo.cpp
  cli/cmd_online.cpp
  cli/cmd_experiments.cpp
  cli/cmd_pil.cpp
  cli/cmd_law.cpp
  cli/cmd_fixed_config.cpp
  cli/cmd_plan.cpp
)
target_include_directories(slosh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(slosh PRIVATE slosh_planner_lib slosh_host_target slosh_host_lib slosh_robot CLI11::CLI11)
target_compile_options(slosh PRIVATE ${SLOSH_HOST_WARNINGS})
