# The folder rules are enforced by what each target may see. Each probe below
# is a source placed where a rule forbids an include; building it must fail
# with "No such file" for that header, while the control probe (same targets,
# allowed includes only) builds. The probes are not part of the normal build.
function(slosh_boundary_probe name source forbidden)
  add_library(${name} STATIC EXCLUDE_FROM_ALL ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  add_test(NAME boundary_${name}
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${name})
  set_tests_properties(boundary_${name} PROPERTIES RESOURCE_LOCK build_tree
    PASS_REGULAR_EXPRESSION "${forbidden}: No such file or directory")
endfunction()

# Firmware code cannot include host-tool code, nor a firmware test.
slosh_boundary_probe(probe_firmware_includes_host firmware_includes_host.c "estimate_run.hpp" slosh_fw_f64)
# The MCU sources cannot reach the host-only designer.
slosh_boundary_probe(probe_mcu_includes_designer mcu_includes_designer.c "slosh/slosh_qdesign.h" slosh_fw_q31)
# The host library cannot include the command-line layer.
slosh_boundary_probe(probe_lib_includes_cli lib_includes_cli.cpp "cli_args.hpp" slosh_host_lib)

# Control: the same targets with allowed includes build.
add_library(probe_allowed STATIC EXCLUDE_FROM_ALL allowed.cpp)
target_link_libraries(probe_allowed PRIVATE slosh_host_lib)
add_test(NAME boundary_probe_allowed COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target probe_allowed)
set_tests_properties(boundary_probe_allowed PROPERTIES RESOURCE_LOCK build_tree)
