// The built-in scenario's generated data (firmware/generated/): the
// committed source equals what the current design writes, and the data
// compiled from it (into this test and into the MCU images) equal it too.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "line_scenario.hpp"
#include "slosh/slosh_scenario_q31.h"

TEST(LineScenario, GeneratedFixedPointDataIsTheCurrentDesign)
{
    const slosh_ctrl_q31_config c = slosh::line_scenario_config_q31();
    const std::string want = slosh::scenario_q31_source(c, slosh::to_setpoint_q31(slosh::line_scenario_setpoint(), c));
    std::ifstream f(std::string(SLOSH_GENERATED_DIR) + "/slosh_scenario_q31.c");
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), want) << "regenerate: build/host/bin/slosh fixed-config --out firmware/generated/slosh_scenario_q31.c";
    EXPECT_EQ(slosh::scenario_q31_source(slosh_scenario_q31_config, slosh_scenario_q31_line), want);
}

// The float images' data (firmware/generated/slosh_scenario_f32.c) are the
// same one definition written out: the committed source equals what the
// generator writes now.
TEST(LineScenario, GeneratedFloatDataIsTheCurrentDefinition)
{
    const std::string want = slosh::scenario_f32_source(slosh::line_scenario_config(), slosh::line_scenario_setpoint());
    std::ifstream f(std::string(SLOSH_GENERATED_DIR) + "/slosh_scenario_f32.c");
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), want) << "regenerate: build/host/bin/slosh fixed-config --out "
                                 "firmware/generated/slosh_scenario_q31.c --float-out firmware/generated/slosh_scenario_f32.c";
}
