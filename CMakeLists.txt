cmake_minimum_required(VERSION 3.20)
project(slosh_control VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SLOSH_BUILD_TESTS "Build the unit and integration tests" ON)
option(SLOSH_BUILD_HOST_TOOLS "Build the host command-line tools" ON)
set(SLOSH_SANITIZE "" CACHE STRING "Sanitizer flags for every target (e.g. address,undefined)")

if(SLOSH_SANITIZE)
  add_compile_options(-fsanitize=${SLOSH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SLOSH_SANITIZE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(CMAKE_CROSSCOMPILING)
  # MCU build: the firmware library and the controller image only.
  enable_testing()
  add_subdirectory(firmware)
  return()
endif()

add_subdirectory(firmware)
if(SLOSH_BUILD_HOST_TOOLS)
  add_subdirectory(host_tools)
  add_subdirectory(lcm_types)
  add_subdirectory(sim)
endif()
if(SLOSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
