# Host tools (C++17): the `slosh` command-line tool and the library behind it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(slosh_host STATIC
  src/motion_law.cpp
  src/motion.cpp
  src/paper_paths.cpp
  src/differentiate.cpp
  src/motion_csv.cpp
  src/simulate.cpp
  src/json.cpp
  src/signal_cleanup.cpp
  src/temp_dir.cpp
  src/file_names.cpp
  src/atomic_file.cpp
  src/plot.cpp
  src/trace_output.cpp
  src/validation.cpp
  src/cli_args.cpp
  src/cmd_params.cpp
  src/cmd_estimate.cpp
  src/cmd_validate.cpp
  src/cmd_bench.cpp
  src/cmd_demo.cpp
  src/cmd_online.cpp
  src/cmd_experiments.cpp
  src/tilt_experiments.cpp
  src/cmd_pil.cpp
  src/pil_bridge.cpp
  src/line_scenario.cpp
  src/cmd_fixed_config.cpp
  src/ctrl_runner.cpp
  src/commanded_motion.cpp
)
target_include_directories(slosh_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slosh_host PUBLIC slosh_core_f64 Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(slosh_host PRIVATE -Wall -Wextra -Wpedantic)

add_executable(slosh src/main.cpp)
target_link_libraries(slosh PRIVATE slosh_host)
