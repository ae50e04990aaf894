# Tests (GoogleTest, registered with CTest), one folder per kind:
#   firmware/    the firmware libraries only (and GoogleTest): float, double and fixed builds, designer
#   host/        the host library, the slosh tool end to end, the float build through its dump program
#   golden/      committed output traces and their generators (diffed by host/test_golden)
#   boundaries/  build-time checks that the folder rules hold (a wrong include fails)
#   sim/         the simulation libraries (arm servo and the simulated arm)
find_package(GTest REQUIRED)
include(GoogleTest)

set(SLOSH_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One GoogleTest program per module: <name>.cpp of the calling folder, linked with the libraries given.
function(slosh_add_gtest name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SLOSH_TEST_DATA_DIR="${SLOSH_TEST_DATA_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(firmware)
add_subdirectory(golden)
add_subdirectory(host)
add_subdirectory(sim)
add_subdirectory(boundaries)
