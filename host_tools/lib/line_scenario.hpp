// line_scenario.hpp - the straight-line scenario the MCU images carry built in
// (firmware/mcu/scenario.h): the one definition, from which the float and the
// fixed images' data are generated (firmware/generated/slosh_scenario_*.c),
// and which the PIL bridge and the tests use.
#pragma once

#include <string>

#include "slosh/slosh_qdesign.h"

namespace slosh {

// Controller configuration (radius 49 mm, fill 78 mm, defaults otherwise).
slosh_ctrl_config line_scenario_config();

// 0.5 m along x while turning 180 deg, compensated.
slosh_setpoint line_scenario_setpoint();

// The fixed-point tick's configuration for the scenario and the setpoint in
// its formats. Throws std::runtime_error if the design fails.
slosh_ctrl_q31_config line_scenario_config_q31();
slosh_setpoint_q31 to_setpoint_q31(const slosh_setpoint &sp, const slosh_ctrl_q31_config &c);

// The C source of firmware/generated/slosh_scenario_f32.c (the float images'
// configuration and setpoint; exact in the double build too) for these values.
std::string scenario_f32_source(const slosh_ctrl_config &c, const slosh_setpoint &line);

// The C source of firmware/generated/slosh_scenario_q31.c for these values.
std::string scenario_q31_source(const slosh_ctrl_q31_config &c, const slosh_setpoint_q31 &line);

// The fields of a configuration's initializer as the generated sources write
// them (one per line, indented, each ending in a comma), for other generated
// data (law_source.hpp).
std::string ctrl_config_f32_fields(const slosh_ctrl_config &c);
std::string ctrl_config_q31_fields(const slosh_ctrl_q31_config &c);

// A real as the float images' sources write it: SLOSH_R(%.17g), read exactly
// as the double value by both float and double builds (rounded once).
std::string c_real_literal(double v);

}  // namespace slosh
