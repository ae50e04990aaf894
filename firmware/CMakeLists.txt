# Firmware core: C11, no heap, no global mutable state.
# Built twice on the host: slosh_core_f64 (double, the host reference used by
# the tools) and slosh_core_f32 (float, the MCU scalar type).
# Fixed-point twin: integers only (no float type, no libm).
set(SLOSH_Q31_SOURCES
  src/slosh_status.c
  src/slosh_kinds.c
  src/slosh_fixmath_q31.c
  generated/slosh_cordic_table.c
  src/slosh_model_q31.c
  src/slosh_height_q31.c
  src/slosh_estimator_q31.c
  src/slosh_fir_q31.c
  src/slosh_tilt_q31.c
  src/slosh_planner_q31.c
  src/slosh_ctrl_q31.c
)

set(SLOSH_CORE_SOURCES
  src/slosh_params.c
  src/slosh_excitation.c
  src/slosh_model.c
  src/slosh_height.c
  src/slosh_estimator.c
  src/slosh_fir.c
  src/slosh_planner.c
  src/slosh_tilt.c
  src/slosh_ctrl.c
  src/slosh_link.c
  src/slosh_session.c
  ${SLOSH_Q31_SOURCES}
)

function(slosh_add_core name real_double)
  add_library(${name} STATIC ${SLOSH_CORE_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_definitions(${name} PUBLIC SLOSH_REAL_DOUBLE=${real_double})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<EQUAL:${real_double},0>:-Wdouble-promotion> -ffp-contract=off)
  target_link_libraries(${name} PUBLIC m)
  if(real_double AND NOT CMAKE_CROSSCOMPILING)
    # Host-only: designs fixed-point scaling from the double-precision model.
    target_sources(${name} PRIVATE src/slosh_q31_design.c)
  endif()
endfunction()

if(CMAKE_CROSSCOMPILING)
  slosh_add_core(slosh_core_f32 0)
  add_subdirectory(mcu)
else()
  slosh_add_core(slosh_core_f64 1)
  slosh_add_core(slosh_core_f32 0)
endif()
