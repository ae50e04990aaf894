// commanded_motion.hpp - running the controller tick on a scenario (a list
// of timed setpoints) and recording the commanded container motion with the
// predicted heights.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "ctrl_runner.hpp"
#include "slosh/slosh_ctrl.h"

namespace slosh {

struct TimedSetpoint {
    long tick;  // issued at this tick
    slosh_setpoint sp;
};

struct CommandedSample {
    double t;
    slosh_ctrl_output out;
};

struct CommandedRun {
    std::vector<CommandedSample> samples;
    double motion_end = 0;  // time the planners came to rest for good
    RunnerStats stats;
    long rejected = 0;                      // setpoints the tick refused
    slosh_status reject_status = SLOSH_OK;  // the tick's status for the first of them
    bool finished = false;                  // false: stopped at max_seconds, not at rest

};

// Runs until every setpoint was issued and the planners rested for `rest` s,
// or until max_seconds of simulated time (then `finished` is false).
CommandedRun run_scenario(const slosh_ctrl_config &cfg, const std::vector<TimedSetpoint> &setpoints, double rest,
                          ClockMode mode = ClockMode::Simulated, double max_seconds = 120);

// Motion CSV of the commanded container base-centre motion: t,x,y,z,vx..az,
// then theta,dtheta,ddtheta when the orientation is a pure yaw throughout,
// else qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz (body-frame rates), then eta_pmd,eta_pen [m].
void write_commanded_csv(std::ostream &out, const CommandedRun &run);

}  // namespace slosh
