# lcm_gen.cmake - C and C++ code from the project's LCM message types.
#
# slosh_lcm_generate(C_TARGET CPP_TARGET FILES...) runs lcm-gen on the .lcm
# files at build time into the build tree (generated code stays out of the
# source tree) and defines
#   C_TARGET    a static library of the generated C (headers "lcmtypes/slosh_<type>.h"),
#   CPP_TARGET  an interface library of the generated C++ (headers "slosh/<type>.hpp"),
# both linking liblcm. Debian's liblcm-dev ships no CMake package and its
# pkg-config file needs glib, so the library is found directly.

find_program(LCM_GEN lcm-gen REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm.h REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)

function(slosh_lcm_generate c_target cpp_target)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(c_sources)
  set(outputs)
  foreach(f ${ARGN})
    get_filename_component(type ${f} NAME_WE)
    list(APPEND c_sources ${out}/c/slosh_${type}.c)
    list(APPEND outputs ${out}/c/slosh_${type}.c ${out}/c/lcmtypes/slosh_${type}.h
                        ${out}/cpp/slosh/${type}.hpp)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/c/lcmtypes ${out}/cpp
    COMMAND ${LCM_GEN} -c --c-cpath ${out}/c --c-hpath ${out}/c/lcmtypes --cinclude lcmtypes ${ARGN}
    COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${out}/cpp ${ARGN}
    DEPENDS ${ARGN}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "lcm-gen: C and C++ message types"
    VERBATIM)
  add_library(${c_target} STATIC ${c_sources})
  target_include_directories(${c_target} SYSTEM PUBLIC ${out}/c ${LCM_INCLUDE_DIR})
  target_link_libraries(${c_target} PUBLIC ${LCM_LIBRARY})
  add_custom_target(${cpp_target}_gen DEPENDS ${outputs})
  add_library(${cpp_target} INTERFACE)
  add_dependencies(${cpp_target} ${cpp_target}_gen)
  target_include_directories(${cpp_target} SYSTEM INTERFACE ${out}/cpp ${LCM_INCLUDE_DIR})
  target_link_libraries(${cpp_target} INTERFACE ${LCM_LIBRARY})
endfunction()
