// The scenario file the simulator and the HIL bridge read
// (host_tools/lib/sim_scenario.hpp): a scenario survives its JSON round trip,
// runs as long as a HIL soak asks for are accepted, and out-of-range or
// non-finite durations are refused with the member named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sim_scenario.hpp"
#include "input_error.hpp"

namespace {

slosh::SimScenario line() { return slosh::tilt_paper_sim_scenario("line", true, true); }

std::string refusal(const slosh::Json &j)
{
    try {
        (void)slosh::sim_scenario_from_json(j, "scenario.json");
    } catch (const slosh::InputError &e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SimScenario, RoundTripKeepsDurations)
{
    slosh::SimScenario s = line();
    s.rest_seconds = 3599.5;
    s.max_seconds = 3630;  // an hour-long soak of 3.6e6 board ticks and its margin
    const slosh::SimScenario r = slosh::sim_scenario_from_json(slosh::sim_scenario_json(s), "scenario.json");
    EXPECT_EQ(r.rest_seconds, s.rest_seconds);
    EXPECT_EQ(r.max_seconds, s.max_seconds);
    EXPECT_EQ(r.setpoints.size(), s.setpoints.size());
}

TEST(SimScenario, DurationsOutOfRangeAreRefused)
{
    const slosh::Json good = slosh::sim_scenario_json(line());
    EXPECT_EQ(refusal(good), "");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const char *member : {"rest_seconds", "max_seconds"})
        for (double v : {-1.0, slosh::kSimMaxSeconds * 1.01, nan}) {
            slosh::Json j = good;
            j[member] = v;
            const std::string why = refusal(j);  // NaN is written as null: "not a number"
            EXPECT_NE(std::isnan(v) ? why : why.find("out of range") == std::string::npos ? "" : why, "")
                << member << " " << v << ": " << why;
        }
    slosh::Json zero = good;
    zero["max_seconds"] = 0.0;
    EXPECT_NE(refusal(zero), "");
}
