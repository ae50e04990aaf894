// line_scenario.hpp - the straight-line scenario the MCU images carry built in
// (firmware/mcu/scenario.h): one definition for the PIL bridge, the
// fixed-point configuration generator and the tests.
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

// The C source of firmware/generated/slosh_scenario_q31.c for these values.
std::string scenario_q31_source(const slosh_ctrl_q31_config &c, const slosh_setpoint_q31 &line);

}  // namespace slosh
